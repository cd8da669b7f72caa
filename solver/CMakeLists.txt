# quadmpc::solver — shooting problems, action models, costs, DDP/FDDP/Box-FDDP (issue: solver).
# The generic core depends only on Eigen and OpenMP; the multibody models (src/multibody/) build
# on quadmpc::dynamics.
quadmpc_add_library(solver
  SOURCES
    src/action.cpp
    src/action_lq.cpp
    src/activation.cpp
    src/activation_augmented_lagrangian.cpp
    src/box_qp.cpp
    src/constraint_report.cpp
    src/constraint_set.cpp
    src/cost.cpp
    src/cost_sum.cpp
    src/dense_kernels.cpp
    src/differential_action.cpp
    src/differential_action_costed.cpp
    src/differential_dynamics.cpp
    src/integrated_euler.cpp
    src/integrated_rk4.cpp
    src/residual.cpp
    src/residual_linear.cpp
    src/shooting_problem.cpp
    src/solver_box_fddp.cpp
    src/solver_ddp.cpp
    src/solver_ddp_parallel_backward.cpp
    src/solver_fddp.cpp
    src/solver_proxddp.cpp
    src/state.cpp
    src/transition_products.cpp
    src/warm_start.cpp
    src/multibody/state_multibody.cpp
    src/multibody/shared_data.cpp
    src/multibody/contact_fwd_dynamics.cpp
    src/multibody/residual_kinematics.cpp
    src/multibody/residual_contact.cpp
    src/multibody/impulse.cpp
    src/multibody/locomotion_problem.cpp
    src/multibody/walking_benchmark.cpp
  PUBLIC_LIBS Eigen3::Eigen quadmpc::dynamics
  PRIVATE_LIBS OpenMP::OpenMP_CXX)
if(QUADMPC_TEAM_STD_THREADS)
  target_compile_definitions(quadmpc_solver PRIVATE QUADMPC_TEAM_STD_THREADS)
endif()

if(QUADMPC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
