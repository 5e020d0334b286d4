// Leaf evaluations from every search thread (or many self-play games),
// batched through one queue so that a network sees batches, not single
// positions.
//
// A Backend evaluates a batch of encoded positions:
//   int input_size() const;      floats per position
//   int num_actions() const;
//   void evaluate(const float* inputs, int batch, float* policy_logits, float* values);
// values[i] is from the view of the player to move in position i. A
// backend is called by one thread at a time: the batcher, or with batches
// of one the caller that holds it (a queue may own several copies).
//
// Callers block until their batch is done: the batcher waits for up to
// max_batch requests, or max_wait after the first, whichever comes first.
// Priors are the softmax of the logits over the legal actions only.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/check.h"
#include "engine/eval_cache.h"
#include "games/game.h"
#include "games/symmetry.h"

namespace arbor {

struct BatchingConfig {
  int max_batch = 16;
  std::chrono::microseconds max_wait{500};
  // Evaluate each position under a random symmetry of the board (and map
  // the policy back), as AlphaGo Zero did.
  bool random_symmetry = false;
};

template <class Backend>
class BatchQueue {
 public:
  BatchQueue(Backend& backend, const BatchingConfig& config)
      : BatchQueue(std::vector<Backend*>{&backend}, config) {}
  // Batches of one on several copies of a net (max_batch 1): each caller
  // runs a free copy itself, so that search threads evaluate at once
  // instead of in turn. The first copy stands for all in backend().
  BatchQueue(std::vector<Backend*> backends, const BatchingConfig& config)
      : backend_(*backends.at(0)), config_(config), free_(std::move(backends)) {
    ARBOR_CHECK_GE(config_.max_batch, 1);
    ARBOR_CHECK(config_.max_batch == 1 || free_.size() == 1);
    inputs_.resize(static_cast<std::size_t>(config_.max_batch * backend_.input_size()));
    logits_.resize(static_cast<std::size_t>(config_.max_batch * backend_.num_actions()));
    values_.resize(static_cast<std::size_t>(config_.max_batch));
    batches_of_size_.assign(static_cast<std::size_t>(config_.max_batch) + 1, 0);
    // Batches of one need no batcher: each caller runs the net itself, in
    // turn, without two thread hand-offs an evaluation.
    if (config_.max_batch > 1) thread_ = std::thread([this] { run(); });
  }
  ~BatchQueue() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  BatchQueue(const BatchQueue&) = delete;
  BatchQueue& operator=(const BatchQueue&) = delete;

  // One position: `input` holds input_size() floats, `logits` receives
  // num_actions() floats. Blocks until evaluated. Thread-safe.
  float evaluate(const float* input, float* logits) {
    if (!thread_.joinable()) {
      Backend* backend = nullptr;
      {
        std::unique_lock lock(mutex_);
        free_cv_.wait(lock, [&] { return !free_.empty(); });
        backend = free_.back();
        free_.pop_back();
        ++batches_of_size_[1];
      }
      float value = 0;
      backend->evaluate(input, 1, logits, &value);
      {
        std::lock_guard lock(mutex_);
        free_.push_back(backend);
      }
      free_cv_.notify_one();
      return value;
    }
    Request r{input, logits, 0.0f, false};
    std::unique_lock lock(mutex_);
    queue_.push_back(&r);
    cv_.notify_one();
    // Woken with every finished batch; each caller checks its own flag, set
    // under the lock, so no wake-up is lost and the batcher never touches a
    // request after its caller has returned.
    done_cv_.wait(lock, [&] { return r.done; });
    return r.value;
  }

  // How many batches of each size (the index) have run so far, for tests
  // and benchmarks: counts, so that a long search's memory does not grow
  // with its evaluations.
  std::vector<long> batches_of_size() const {
    std::lock_guard lock(mutex_);
    return batches_of_size_;
  }

  const Backend& backend() const { return backend_; }

 private:
  struct Request {
    const float* input;
    float* logits;
    float value;
    bool done;  // guarded by mutex_
  };

  void run() {
    const auto in = static_cast<std::size_t>(backend_.input_size());
    const auto na = static_cast<std::size_t>(backend_.num_actions());
    std::vector<Request*> batch;
    while (true) {
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
        if (stop_ && queue_.empty()) return;
        const auto deadline = std::chrono::steady_clock::now() + config_.max_wait;
        cv_.wait_until(lock, deadline, [&] {
          return stop_ || static_cast<int>(queue_.size()) >= config_.max_batch;
        });
        const std::size_t n = std::min(queue_.size(), static_cast<std::size_t>(config_.max_batch));
        batch.assign(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
        queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
        ++batches_of_size_[n];
      }
      for (std::size_t i = 0; i < batch.size(); ++i)
        std::copy_n(batch[i]->input, in, inputs_.data() + i * in);
      backend_.evaluate(inputs_.data(), static_cast<int>(batch.size()), logits_.data(),
                        values_.data());
      {
        std::lock_guard lock(mutex_);
        for (std::size_t i = 0; i < batch.size(); ++i) {
          std::copy_n(logits_.data() + i * na, na, batch[i]->logits);
          batch[i]->value = values_[i];
          batch[i]->done = true;
        }
      }
      done_cv_.notify_all();
    }
  }

  Backend& backend_;
  BatchingConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;       // the batcher waits for requests
  std::condition_variable done_cv_;  // callers wait for their answers
  std::condition_variable free_cv_;  // batches of one: callers wait for a free copy
  std::vector<Backend*> free_;       // batches of one: the copies no caller is running
  std::deque<Request*> queue_;
  std::vector<long> batches_of_size_;
  bool stop_ = false;
  std::vector<float> inputs_, logits_, values_;
  std::thread thread_;
};

// The Evaluator the search holds: a copyable handle on a shared queue.
template <Game S, class Backend>
class BatchingEvaluator {
 public:
  static constexpr bool kGivesPriors = true;

  // `cache` may be null (no cache); it may be shared by many evaluators,
  // which then draw each position's symmetry from its key and `salt` (give
  // every batch of games its own, as a seed).
  BatchingEvaluator(std::shared_ptr<BatchQueue<Backend>> queue, bool random_symmetry,
                    std::shared_ptr<EvalCache> cache = nullptr, std::uint64_t salt = 0)
      : queue_(std::move(queue)),
        random_symmetry_(random_symmetry),
        cache_(std::move(cache)),
        salt_(salt) {}

  Returns evaluate(const S& state, const ActionList& actions, std::span<float> priors, Rng& rng) {
    // Per-thread scratch, sized once: no allocation per evaluation.
    thread_local std::vector<float> planes, moved, logits;
    // The planes of the net's own feature set, whatever the state's.
    const PlaneShape own = state.plane_shape();
    const PlaneShape shape =
        plane_shape_for(state, queue_->backend().input_size() / (own.height * own.width));
    ARBOR_CHECK_EQ(shape.size(), queue_->backend().input_size());
    planes.resize(static_cast<std::size_t>(shape.size()));
    logits.resize(static_cast<std::size_t>(state.num_actions()));
    encode_for(state, shape.planes, planes);
    std::uint64_t key = 0;
    float v = 0;
    if (cache_ && !priors.empty()) {
      key = EvalCache::key_of(planes, actions.size());
      if (cache_->lookup(key, priors, v)) return returns_of(state, v);
    }
    int sym = 0;
    if (random_symmetry_ && state.num_symmetries() == kDihedralCount &&
        shape.height == shape.width) {
      // With a cache (shared by the games of a worker), the symmetry is the
      // position's own, drawn from its key and the salt: what one game
      // caches is what any other would have computed, and a hit draws
      // nothing from the search's generator, so a game does not depend on
      // the others' timing. (The salt keeps one position from being seen
      // the same way by every batch of games.)
      sym = cache_ && !priors.empty() ? static_cast<int>(Rng(key ^ salt_).next() % kDihedralCount)
                                      : static_cast<int>(rng.uniform(kDihedralCount));
      moved.resize(planes.size());
      transform_planes(shape, sym, planes, moved);
      std::swap(planes, moved);
    }
    v = queue_->evaluate(planes.data(), logits.data());
    if (!priors.empty()) {
      float top = -INFINITY;
      for (std::size_t i = 0; i < actions.size(); ++i)
        top =
            std::max(top, logits[static_cast<std::size_t>(state.symmetry_action(sym, actions[i]))]);
      float total = 0;
      for (std::size_t i = 0; i < actions.size(); ++i) {
        priors[i] = std::exp(
            logits[static_cast<std::size_t>(state.symmetry_action(sym, actions[i]))] - top);
        total += priors[i];
      }
      for (std::size_t i = 0; i < actions.size(); ++i) priors[i] /= total;
      if (cache_) cache_->insert(key, priors, v);
    }
    return returns_of(state, v);
  }

 private:
  static Returns returns_of(const S& state, float v) {
    Returns r{};
    r[state.to_move()] = v;
    r[1 - state.to_move()] = -v;
    return r;
  }

  std::shared_ptr<BatchQueue<Backend>> queue_;
  bool random_symmetry_;
  std::shared_ptr<EvalCache> cache_;
  std::uint64_t salt_;
};

}  // namespace arbor
