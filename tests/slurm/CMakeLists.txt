# Sweeps on a real (one-node) Slurm cluster: tools/slurm-sweep.sbatch as an array job, the union of
# the shards = the unsharded sweep. The script exits 77 (skipped, with the reason) where the cluster
# cannot start: not root, slurm-wlm or munge missing. RUN_SERIAL: its daemons and jobs want the cores.
if(TARGET dmiasim)
  add_test(NAME slurm/array_job_shards_equal_the_sweep
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:dmiasim>
      ${PROJECT_SOURCE_DIR}/tools/slurm-sweep.sbatch ${PROJECT_SOURCE_DIR}/scenarios/examples/crawler.yaml
      ${CMAKE_CURRENT_BINARY_DIR}/cluster)
  set_tests_properties(slurm/array_job_shards_equal_the_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
    RUN_SERIAL TRUE)
endif()
