# `huddle experiment --slurm`: the batch scripts and their submission without a cluster
# (slurm_test.cpp, fast), and on a real one-node cluster, labelled `slow` and `slurm`: the
# scripts with a fake huddle (slurm_cluster_test.cpp) and a real experiment run both ways
# (slurm_experiment_test.sh). A CTest fixture starts the cluster (scripts/slurm-cluster.sh)
# before those tests and stops it after, whatever they did; they take turns on it. The cluster
# needs root and scripts/install-deps.sh --slurm, as scripts/test.sh does.
if(NOT TARGET huddle_experiment)
  return()
endif()
huddle_add_test(slurm_test SOURCES slurm_test.cpp LIBS huddle_experiment)

# The cluster's folder is written here by the start and read by the tests and the stop.
set(cluster_record ${CMAKE_CURRENT_BINARY_DIR}/slurm-cluster)
set(cluster_script ${PROJECT_SOURCE_DIR}/scripts/slurm-cluster.sh)
add_test(NAME SlurmClusterStart COMMAND bash ${cluster_script} start --record ${cluster_record})
add_test(NAME SlurmClusterStop COMMAND bash ${cluster_script} stop --record ${cluster_record})
set_tests_properties(SlurmClusterStart PROPERTIES FIXTURES_SETUP slurm_cluster)
set_tests_properties(SlurmClusterStop PROPERTIES FIXTURES_CLEANUP slurm_cluster)
set_tests_properties(SlurmClusterStart SlurmClusterStop PROPERTIES TIMEOUT 60 LABELS "slow;slurm")

huddle_add_test(slurm_cluster_test SLOW SOURCES slurm_cluster_test.cpp LIBS huddle_experiment)
target_compile_definitions(slurm_cluster_test
                           PRIVATE HUDDLE_SLURM_CLUSTER_RECORD="${cluster_record}")
# The discovered tests need the cluster: their properties are set by a script CTest reads after
# it has read the list the discovery made (as tests/CMakeLists.txt does for `tsan`).
set(cluster_properties ${CMAKE_CURRENT_BINARY_DIR}/slurm_cluster_test_properties.cmake)
file(WRITE ${cluster_properties}
     "if(slurm_cluster_test_TESTS)\n"
     "  set_tests_properties(\${slurm_cluster_test_TESTS} PROPERTIES FIXTURES_REQUIRED\n"
     "    slurm_cluster RESOURCE_LOCK slurm_cluster TIMEOUT 600 LABELS \"slow;slurm\")\n"
     "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${cluster_properties})

if(NOT TARGET huddle)
  return()
endif()
add_test(NAME SlurmExperimentTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_experiment_test.sh $<TARGET_FILE:huddle>
                 ${cluster_record}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(SlurmExperimentTest PROPERTIES FIXTURES_REQUIRED slurm_cluster
                     RESOURCE_LOCK slurm_cluster TIMEOUT 600 LABELS "slow;slurm")
