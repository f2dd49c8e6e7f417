# `huddle experiment --slurm`: the batch scripts and their submission without a cluster
# (slurm_test.cpp, fast), and on a real one-node cluster (slurm_experiment_test.sh, labelled
# `slow` and `slurm`): a CTest fixture starts the cluster (scripts/slurm-cluster.sh) before the
# test and stops it after, whatever the test did. The cluster needs root and
# scripts/install-deps.sh --slurm, as scripts/test.sh does.
if(NOT TARGET huddle_experiment)
  return()
endif()
huddle_add_test(slurm_test SOURCES slurm_test.cpp LIBS huddle_experiment)

if(NOT TARGET huddle)
  return()
endif()
# The cluster's folder is written here by the start and read by the test and the stop.
set(cluster_record ${CMAKE_CURRENT_BINARY_DIR}/slurm-cluster)
set(cluster_script ${PROJECT_SOURCE_DIR}/scripts/slurm-cluster.sh)
add_test(NAME SlurmClusterStart COMMAND bash ${cluster_script} start --record ${cluster_record})
add_test(NAME SlurmClusterStop COMMAND bash ${cluster_script} stop --record ${cluster_record})
add_test(NAME SlurmExperimentTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_experiment_test.sh $<TARGET_FILE:huddle>
                 ${cluster_record}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(SlurmClusterStart PROPERTIES FIXTURES_SETUP slurm_cluster)
set_tests_properties(SlurmClusterStop PROPERTIES FIXTURES_CLEANUP slurm_cluster)
set_tests_properties(SlurmExperimentTest PROPERTIES FIXTURES_REQUIRED slurm_cluster)
set_tests_properties(SlurmClusterStart SlurmClusterStop PROPERTIES TIMEOUT 60 LABELS "slow;slurm")
set_tests_properties(SlurmExperimentTest PROPERTIES TIMEOUT 600 LABELS "slow;slurm")
