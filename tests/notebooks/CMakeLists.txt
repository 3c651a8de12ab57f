# The notebooks under notebooks/ executed headless (Debian's jupyter-nbconvert + python3-ipykernel,
# python3-h5py, python3-matplotlib). Each one runs the freshly built `stripes`, writes its figures and
# HDF5 files into this build directory and fails on any failed assertion.  ctest -L notebooks
find_program(STRIPES_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT STRIPES_SYSTEM_PYTHON3)
  message(STATUS "notebooks: /usr/bin/python3 not found, notebook tests not registered")
  return()
endif()

foreach(nb IN ITEMS rheology dispersion spectrum collapse accuracy calibration onset validation)
  add_test(NAME notebooks.${nb}
    COMMAND ${STRIPES_SYSTEM_PYTHON3} -m jupyter nbconvert --to notebook --execute
            --ExecutePreprocessor.timeout=300
            --output-dir ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_SOURCE_DIR}/notebooks/${nb}.ipynb)
  set_tests_properties(notebooks.${nb} PROPERTIES
    LABELS notebooks
    TIMEOUT 600
    ENVIRONMENT "STRIPES_BIN=$<TARGET_FILE:stripes_cmd>;STRIPES_ROOT=${CMAKE_SOURCE_DIR};STRIPES_NB_OUT=${CMAKE_CURRENT_BINARY_DIR}/${nb};PYDEVD_DISABLE_FILE_VALIDATION=1")
endforeach()
