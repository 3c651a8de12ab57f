# `stripes dispersion` against stored reference sweeps (models I and C on the two shipped cases),
# and the same sweep under mpirun -n 2.
foreach(c jop2006 prl2009)
  foreach(m I C)
    add_test(NAME regression.dispersion_${c}_${m}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_compare.py reference $<TARGET_FILE:stripes_cmd>
              ${CMAKE_SOURCE_DIR}/cases/${c}.yaml ${m} ${CMAKE_CURRENT_SOURCE_DIR}/data/dispersion_${c}_${m}.csv)
    set_tests_properties(regression.dispersion_${c}_${m} PROPERTIES LABELS regression)
  endforeach()
endforeach()
add_test(NAME regression.mpirun_two_ranks
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_compare.py mpi $<TARGET_FILE:stripes_cmd>
          ${CMAKE_SOURCE_DIR}/cases/jop2006.yaml C)
set_tests_properties(regression.mpirun_two_ranks PROPERTIES LABELS regression PROCESSORS 2)
# Rows that are not stable: unstable (dense_unstable, model C just above the stripe onset), ill-posed
# (illposed_kx, model I below Barker's window at k_x = 1), unresolved (dense_capped: the ladder
# capped at degree 41).
foreach(cm dense_unstable:C illposed_kx:I dense_capped:C)
  string(REPLACE ":" ";" parts ${cm})
  list(GET parts 0 c)
  list(GET parts 1 m)
  add_test(NAME regression.dispersion_${c}_${m}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_compare.py reference $<TARGET_FILE:stripes_cmd>
            ${CMAKE_CURRENT_SOURCE_DIR}/cases/${c}.yaml ${m} ${CMAKE_CURRENT_SOURCE_DIR}/data/dispersion_${c}_${m}.csv)
  set_tests_properties(regression.dispersion_${c}_${m} PROPERTIES LABELS regression)
endforeach()
