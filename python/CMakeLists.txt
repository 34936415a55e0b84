# SPDX-License-Identifier: Apache-2.0
# `import duet`: a pybind11 module over the C++ libraries (Debian's pybind11-dev, python3-numpy). Built when
# pybind11 is there (scripts/packages-test.txt installs it); importable from build/python, installed by
# `cmake --install` into the interpreter's dist-packages.
# The interpreter is Debian's (/usr/bin/python3, whose numpy the tests use), not whatever python3 comes first on PATH.
find_program(DUET_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT DUET_PYTHON)
  find_program(DUET_PYTHON NAMES python3)
endif()
set(PYTHON_EXECUTABLE ${DUET_PYTHON} CACHE FILEPATH "The Python the duet module is built for" FORCE)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: no Python module (apt-get install pybind11-dev python3-numpy)")
  return()
endif()
set(DUET_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(duet_python MODULE NO_EXTRAS src/module.cpp src/dq_bindings.cpp src/kinematics_bindings.cpp src/run_bindings.cpp src/wire_bindings.cpp src/planner_bindings.cpp)
target_link_libraries(duet_python PRIVATE duet::kinematics duet::dq duet::core duet::lockstep duet::bag duet::launch duet::mw)
set_target_properties(duet_python PROPERTIES OUTPUT_NAME _duet LIBRARY_OUTPUT_DIRECTORY ${DUET_PYTHON_DIR}/duet)
target_compile_options(duet_python PRIVATE ${DUET_WARNINGS})
target_compile_features(duet_python PRIVATE cxx_std_20)
foreach(f __init__.py sim.py bag.py wire.py)
  configure_file(duet/${f} ${DUET_PYTHON_DIR}/duet/${f} COPYONLY)
endforeach()
# lib/python3.X/dist-packages under the prefix: on sys.path of Debian's interpreter for /usr/local (the default)
# and for /usr.
execute_process(COMMAND ${DUET_PYTHON} -c "import sys; print('%d.%d' % sys.version_info[:2])"
                OUTPUT_VARIABLE DUET_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE)
set(DUET_PYTHON_SITE lib/python${DUET_PYTHON_VERSION}/dist-packages)
install(TARGETS duet_python LIBRARY DESTINATION ${DUET_PYTHON_SITE}/duet)
install(FILES duet/__init__.py duet/sim.py duet/bag.py duet/wire.py DESTINATION ${DUET_PYTHON_SITE}/duet)
if(DUET_BUILD_TESTS)
  add_test(NAME python_test COMMAND ${DUET_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_test PROPERTIES LABELS "unit;dds"
                       ENVIRONMENT "${DUET_TEST_NETWORK_ENV};PYTHONPATH=${DUET_PYTHON_DIR};DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR};DUET_BINARY=$<TARGET_FILE:duet>;PYTHONDONTWRITEBYTECODE=1")
  duet_test_domain_log(python_test)
  add_dependencies(duet_python duet duet_arm)  # the tests run the CLI and command the real arm component
  add_test(NAME python_install_test COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_install.sh ${CMAKE_BINARY_DIR} ${DUET_PYTHON}
           ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_install_test PROPERTIES LABELS unit ENVIRONMENT "${DUET_TEST_NETWORK_ENV}")
  duet_test_domain_log(python_install_test)
  # The benchmark beside C++ (bench/python/kinematics_bench.py), run small: it runs and prints its table.
  add_test(NAME bench_python_smoke COMMAND ${DUET_PYTHON} ${PROJECT_SOURCE_DIR}/bench/python/kinematics_bench.py 2000)
  set_tests_properties(bench_python_smoke PROPERTIES LABELS bench PASS_REGULAR_EXPRESSION "fkm_and_jacobian_batch"
                       ENVIRONMENT "PYTHONPATH=${DUET_PYTHON_DIR};DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  # examples/duet_tour.ipynb executed with Debian's nbclient and ipykernel (matplotlib figures into build/examples).
  add_test(NAME python_notebook_test COMMAND ${DUET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_notebook.py
           ${PROJECT_SOURCE_DIR}/examples/duet_tour.ipynb ${CMAKE_BINARY_DIR}/examples)
  set_tests_properties(python_notebook_test PROPERTIES LABELS unit
                       ENVIRONMENT "${DUET_TEST_NETWORK_ENV};PYTHONPATH=${DUET_PYTHON_DIR};DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
  duet_test_domain_log(python_notebook_test)
endif()
