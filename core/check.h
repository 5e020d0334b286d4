// Two tiers of checks. ARBOR_CHECK* are always on: they guard invariants whose
// violation would corrupt a game or a database, and they print both operands.
// ARBOR_DCHECK* compile to nothing in release builds and may sit on hot paths.
#pragma once

#include <sstream>
#include <string>

namespace arbor::detail {

[[noreturn]] void check_failed(const char* file, int line, const char* expr,
                               const std::string& detail);

template <class A, class B>
[[noreturn]] void check_op_failed(const char* file, int line, const char* expr, const A& a,
                                  const B& b) {
  std::ostringstream os;
  os << "(" << a << " vs " << b << ")";
  check_failed(file, line, expr, os.str());
}

}  // namespace arbor::detail

#define ARBOR_CHECK(cond)                                                      \
  do {                                                                         \
    if (!(cond)) ::arbor::detail::check_failed(__FILE__, __LINE__, #cond, ""); \
  } while (0)

#define ARBOR_CHECK_OP(a, op, b)                                                             \
  do {                                                                                       \
    const auto& arbor_check_a = (a);                                                         \
    const auto& arbor_check_b = (b);                                                         \
    if (!(arbor_check_a op arbor_check_b))                                                   \
      ::arbor::detail::check_op_failed(__FILE__, __LINE__, #a " " #op " " #b, arbor_check_a, \
                                       arbor_check_b);                                       \
  } while (0)

#define ARBOR_CHECK_EQ(a, b) ARBOR_CHECK_OP(a, ==, b)
#define ARBOR_CHECK_NE(a, b) ARBOR_CHECK_OP(a, !=, b)
#define ARBOR_CHECK_LT(a, b) ARBOR_CHECK_OP(a, <, b)
#define ARBOR_CHECK_LE(a, b) ARBOR_CHECK_OP(a, <=, b)
#define ARBOR_CHECK_GT(a, b) ARBOR_CHECK_OP(a, >, b)
#define ARBOR_CHECK_GE(a, b) ARBOR_CHECK_OP(a, >=, b)

#ifdef NDEBUG
#define ARBOR_DCHECK(cond) \
  do {                     \
    (void)sizeof(cond);    \
  } while (0)
#define ARBOR_DCHECK_OP(a, op, b) \
  do {                            \
    (void)sizeof((a)op(b));       \
  } while (0)
#else
#define ARBOR_DCHECK(cond) ARBOR_CHECK(cond)
#define ARBOR_DCHECK_OP(a, op, b) ARBOR_CHECK_OP(a, op, b)
#endif

#define ARBOR_DCHECK_EQ(a, b) ARBOR_DCHECK_OP(a, ==, b)
#define ARBOR_DCHECK_NE(a, b) ARBOR_DCHECK_OP(a, !=, b)
#define ARBOR_DCHECK_LT(a, b) ARBOR_DCHECK_OP(a, <, b)
#define ARBOR_DCHECK_LE(a, b) ARBOR_DCHECK_OP(a, <=, b)
#define ARBOR_DCHECK_GT(a, b) ARBOR_DCHECK_OP(a, >, b)
#define ARBOR_DCHECK_GE(a, b) ARBOR_DCHECK_OP(a, >=, b)
