# Reruns the small committed sweep of bench/results/README.md and compares
# its CSV with the committed one byte for byte (ctest label "statistical").
# -DACCURACY=<bench/accuracy> -DEXPECTED=<committed csv> -DOUT=<new csv>
execute_process(
  COMMAND ${ACCURACY} --sigmas=0,0.5 --outlier_fractions=0,0.2 --trials=20
          --seed=2026 --threads=2 --out=${OUT}
  RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "accuracy exited with ${status}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${EXPECTED}
                RESULT_VARIABLE differs)
if(NOT differs EQUAL 0)
  message(FATAL_ERROR "${OUT} differs from ${EXPECTED}: the code no longer "
          "reproduces bench/results; rerun the sweeps of "
          "bench/results/README.md and commit their CSVs")
endif()
