#pragma once
/// @file dirichlet.hpp
/// Boundary conditions by elimination, not penalties (docs/solvers.md).
///
/// Given A (n × n), the constrained ("boundary") indices B with values g_B
/// and the rest I, the reduced system
///
///     A_II x_I = b_I − A_IB g_B,     x_B = g_B
///
/// is factored once (by a LinearSolver) and solved for any number of
/// right-hand sides and boundary values; the full vector is scattered
/// back. Rows b_B of the right-hand side are ignored (the equations of the
/// constrained unknowns are replaced by x_B = g_B).
///
/// Neumann conditions are natural: nothing is eliminated. A pure-Neumann
/// problem (no constrained index) has the constant in the kernel of A;
/// `ConstantKernel` says what to do about it: refuse (the LinearSolver's
/// check throws a SolverError saying how to fix it), pin one value, or
/// solve in the complement of the constants (mean zero).

#include <dec/solvers/linear_solver.hpp>

namespace dec::solvers {

enum class ConstantKernel {
  /// Solve A as given: a singular pure-Neumann A is refused with a message.
  none,
  /// x[pin_index] = pin_value, eliminated like a Dirichlet value. The
  /// equation of that row is dropped: b must be compatible (1ᵀb = 0)
  /// for A x = b to hold there too; report().relative_residual is the
  /// residual of every equation and shows it.
  pin,
  /// b is projected onto the range of A, which for a symmetric A with
  /// kernel span{1} is 1^⊥: b ← b − mean(b)·1 (the Euclidean mean, since the
  /// range is orthogonal to the kernel in the Euclidean inner product);
  /// the system is solved with one value pinned, and the weighted mean
  /// Σ wᵢxᵢ / Σ wᵢ is removed (w = mean_weights, or all ones).
  mean_zero,
};

struct DirichletOptions {
  SolverOptions solver;
  MatrixKind kind = MatrixKind::spd;
  /// Used only when the constrained list is empty.
  ConstantKernel constant_kernel = ConstantKernel::none;
  Index pin_index = 0;
  double pin_value = 0;
  /// Weights of the mean removed by ConstantKernel::mean_zero (e.g. the
  /// primal ⋆0, for the L² mean); empty = all ones.
  Eigen::VectorXd mean_weights;
};

class DirichletProblem {
 public:
  /// Forms and factors A_II. `constrained` may be in any order; repeats
  /// are an error.
  /// @throws InputError on a non-square A, an index out of range or
  ///         repeated, every unknown constrained, pin/mean_zero asked with
  ///         constrained indices, bad mean weights; and whatever
  ///         LinearSolver::factor throws for A_II.
  DirichletProblem(const SparseMatrix& A, const std::vector<Index>& constrained, DirichletOptions options = {});
  ~DirichletProblem();
  DirichletProblem(DirichletProblem&&) noexcept;
  DirichletProblem& operator=(DirichletProblem&&) noexcept;

  /// The full solution (n): x_B = values (in the order of `constrained`),
  /// x_I from the reduced system. `values` is empty for a pure-Neumann
  /// problem. @throws InputError on size mismatches or NaN/Inf.
  Eigen::VectorXd solve(const Eigen::Ref<const Eigen::VectorXd>& b,
                        const Eigen::Ref<const Eigen::VectorXd>& values = Eigen::VectorXd());
  /// Many right-hand sides: B is n × m, values |constrained| × m (or
  /// |constrained| × 1, the same values for every column).
  Eigen::MatrixXd solve_many(const Eigen::Ref<const Eigen::MatrixXd>& B, const Eigen::Ref<const Eigen::MatrixXd>& values);

  Index size() const { return n_; }
  /// Unknowns of the reduced system, ascending.
  const std::vector<Index>& free_indices() const { return free_; }
  /// The constrained indices in the caller's order (with the pin, if any).
  const std::vector<Index>& constrained_indices() const { return constrained_; }
  /// The reduced solver's report (of the last solve). Its relative_residual
  /// is ‖(A x − b)_I‖ / ‖b_I − A_IB g_B‖, the reduced system's; for a pure-
  /// Neumann problem (pin, mean_zero) it is ‖A x − b̃‖ / ‖b̃‖ over all rows,
  /// b̃ = b (pin) or b projected onto the range (mean_zero).
  /// residual_history is the reduced solver's; its last entry is this
  /// relative_residual (for pin and mean_zero the one over all rows).
  const SolveReport& report() const { return report_; }
  const LinearSolver& solver() const { return solver_; }

 private:
  Index n_ = 0;
  DirichletOptions options_;
  std::vector<Index> constrained_, free_;
  SparseMatrix A_II_, A_IB_, A_full_;  // A_full_: kept for a pure-Neumann residual only
  LinearSolver solver_;
  SolveReport report_;
};

}  // namespace dec::solvers
