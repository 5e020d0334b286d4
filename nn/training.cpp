#include "nn/training.h"

#include "core/check.h"

namespace arbor::nn {

void TrainingBatch::resize(const NetConfig& config, int n, bool with_legal) {
  size = n;
  inputs.assign(static_cast<std::size_t>(n) * config.input_size(), 0.0f);
  policy.assign(static_cast<std::size_t>(n) * config.num_actions, 0.0f);
  value.assign(static_cast<std::size_t>(n), 0.0f);
  legal.assign(with_legal ? static_cast<std::size_t>(n) * config.num_actions : 0, 1);
  const auto aux = config.aux_heads ? static_cast<std::size_t>(n) : 0;
  ownership.assign(aux * config.area(), 0.0f);
  score.assign(aux, 0.0f);
  aux_mask.assign(aux, 0.0f);
}

namespace {
struct Outputs {
  Buffer<float> logits, values, dlogits, dvalues;
  Buffer<float> ownership, score, downership, dscore;
  bool aux = false;
};

bool trains_aux(const PolicyValueNet<float>& net, const TrainingBatch& batch) {
  return net.config().aux_heads != 0 &&
         (batch.ownership_weight != 0.0f || batch.score_weight != 0.0f);
}

LossTerms forward_loss(PolicyValueNet<float>& net, const TrainingBatch& batch, double l2,
                       bool training, Outputs& o) {
  const NetConfig& c = net.config();
  const auto n = static_cast<std::size_t>(batch.size);
  o.logits.resize(n * c.num_actions);
  o.dlogits.resize(n * c.num_actions);
  o.values.resize(n);
  o.dvalues.resize(n);
  o.aux = trains_aux(net, batch);
  if (o.aux) {
    ARBOR_CHECK_EQ(batch.aux_mask.size(), n);
    o.ownership.resize(n * c.area());
    o.downership.resize(n * c.area());
    o.score.resize(n);
    o.dscore.resize(n);
  }
  net.forward(batch.inputs, batch.size, o.logits, o.values, training,
              o.aux ? AuxSpans<float>{o.ownership, o.score} : AuxSpans<float>{});
  LossTerms loss =
      policy_value_loss<float>(o.logits, o.values, batch.policy, batch.value, batch.legal,
                               batch.size, c.num_actions, o.dlogits, o.dvalues);
  if (o.aux) {
    aux_loss<float>(o.ownership, o.score, batch.ownership, batch.score, batch.aux_mask, batch.size,
                    c.area(), o.downership, o.dscore, loss);
    for (float& d : o.downership) d *= batch.ownership_weight;
    for (float& d : o.dscore) d *= batch.score_weight;
  }
  loss.l2 = net.l2_penalty(l2);
  if (batch.policy_weight != 1.0f)
    for (float& d : o.dlogits) d *= batch.policy_weight;
  if (batch.value_weight != 1.0f)
    for (float& d : o.dvalues) d *= batch.value_weight;
  return loss;
}
}  // namespace

StepReport train_step(PolicyValueNet<float>& net, Optimizer& optimizer, const TrainingBatch& batch,
                      double l2) {
  thread_local Outputs o;
  StepReport report;
  report.learning_rate = optimizer.learning_rate();
  // A head whose loss term is off is left exactly as it was.
  net.freeze_policy_head(batch.policy_weight == 0);
  net.freeze_value_head(batch.value_weight == 0);
  net.freeze_aux_heads(!trains_aux(net, batch));
  report.loss = forward_loss(net, batch, l2, true, o);
  net.zero_grad();
  net.backward(o.dlogits, o.dvalues,
               o.aux ? AuxSpans<const float>{o.downership, o.dscore} : AuxSpans<const float>{});
  net.add_l2_gradient(l2);
  report.grad_norm = optimizer.step(net);
  return report;
}

LossTerms evaluate_loss(PolicyValueNet<float>& net, const TrainingBatch& batch, double l2) {
  Outputs o;
  return forward_loss(net, batch, l2, false, o);
}

}  // namespace arbor::nn
