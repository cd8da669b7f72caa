# Tests of the generic solver core (issue: solver). Each file is one concern.
quadmpc_add_gtest(solver_lq_test SOURCES lq_riccati_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_convergence_test SOURCES convergence_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_derivatives_test SOURCES derivatives_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_box_test SOURCES box_test.cpp LIBS quadmpc::solver)
# Uses 2 OpenMP threads, but stays out of the "threading" label: libgomp is not built for
# ThreadSanitizer, whose reports on OpenMP barriers are false positives.
quadmpc_add_gtest(solver_parallel_test SOURCES parallel_test.cpp LIBS quadmpc::solver
  LABELS threading)
quadmpc_add_gtest(solver_parallel_riccati_test SOURCES parallel_riccati_test.cpp
  LIBS quadmpc::solver LABELS threading)
quadmpc_add_gtest(solver_warm_start_test SOURCES warm_start_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_allocation_test SOURCES allocation_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_fddp_step_test SOURCES fddp_step_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_manifold_test SOURCES manifold_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_dense_kernels_test SOURCES dense_kernels_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_transition_products_test SOURCES transition_products_test.cpp
  LIBS quadmpc::solver)
# Multibody models (q12 robot): state, contact dynamics, residuals, standing/locomotion problems.
quadmpc_add_gtest(solver_multibody_state_test SOURCES multibody_state_test.cpp
  LIBS quadmpc::solver)
quadmpc_add_gtest(solver_multibody_derivatives_test SOURCES multibody_derivatives_test.cpp
  LIBS quadmpc::solver)
quadmpc_add_gtest(solver_multibody_standing_test SOURCES multibody_standing_test.cpp
  LIBS quadmpc::solver)
quadmpc_add_gtest(solver_multibody_impulse_test SOURCES multibody_impulse_test.cpp
  LIBS quadmpc::solver)
quadmpc_add_gtest(solver_multibody_locomotion_test SOURCES multibody_locomotion_test.cpp
  LIBS quadmpc::solver)
quadmpc_add_gtest(solver_multibody_walking_benchmark_test SOURCES
  multibody_walking_benchmark_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_multibody_transition_factors_test SOURCES
  multibody_transition_factors_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_multibody_cost_support_test SOURCES multibody_cost_support_test.cpp
  LIBS quadmpc::solver)
quadmpc_add_gtest(solver_multibody_shared_scratch_test SOURCES multibody_shared_scratch_test.cpp
  LIBS quadmpc::solver)
quadmpc_add_gtest(solver_multibody_gauss_newton_test SOURCES multibody_gauss_newton_test.cpp
  LIBS quadmpc::solver)
# ProxDDP (constraints by the proximal method of multipliers).
quadmpc_add_gtest(solver_proxddp_lq_test SOURCES proxddp_lq_test.cpp LIBS quadmpc::solver)
quadmpc_add_gtest(solver_proxddp_robustness_test SOURCES proxddp_robustness_test.cpp
  LIBS quadmpc::solver)
quadmpc_add_gtest(solver_constraint_activation_test SOURCES constraint_activation_test.cpp
  LIBS quadmpc::solver)
quadmpc_add_gtest(solver_proxddp_locomotion_test SOURCES proxddp_locomotion_test.cpp
  LIBS quadmpc::solver)
# The Ipopt cross-check (skipped without Ipopt).
add_subdirectory(ipopt)
