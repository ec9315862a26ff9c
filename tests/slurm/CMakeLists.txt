# launch_scripts/montecarlo_slurm.sh against a real Slurm (label "slurm"; run alone with ctest -L slurm):
# the test starts munged, slurmctld and slurmd (Debian's slurm-wlm, munge) as root in a network
# namespace of its own, runs sharded campaigns (merged bytes == one machine's, a failed shard named
# and resubmitted) and prints the throughput against fcs_sim montecarlo --jobs 2.
# Exit 77: Slurm cannot start here (not root, packages missing, no namespace), with the reason.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME slurm_montecarlo
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_montecarlo_slurm.py
                 --fcs-sim $<TARGET_FILE:fcs_sim> --script ${PROJECT_SOURCE_DIR}/launch_scripts/montecarlo_slurm.sh
                 --throughput-runs 80)  # (the figure only: 80 runs of the augmented EKF take as long as 200 did before it)
set_tests_properties(slurm_montecarlo PROPERTIES LABELS "slurm" TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
