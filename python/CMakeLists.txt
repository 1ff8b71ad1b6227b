# The Python module: build/python/tangle/ (the package, with the compiled _tangle beside
# __init__.py), for Debian's Python 3 and pybind11. `PYTHONPATH=build/python python3 -c
# "import tangle"`; installed under the prefix's Python site-packages folder.
pybind11_add_module(_tangle NO_EXTRAS tangle_module.cpp)  # NO_EXTRAS: no LTO (a slow link on 2 cores)
target_link_libraries(_tangle PRIVATE tangle::tangle tangle_options)
set(TANGLE_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/tangle)
set_target_properties(_tangle PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TANGLE_PYTHON_DIR})
configure_file(tangle/__init__.py ${TANGLE_PYTHON_DIR}/__init__.py COPYONLY)

execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('purelib', vars={'base': '', 'platbase': ''}).lstrip('/'))"
                OUTPUT_VARIABLE TANGLE_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
if(BUILD_SHARED_LIBS)
  file(RELATIVE_PATH _tangle_to_lib /${TANGLE_PYTHON_SITE}/tangle /${CMAKE_INSTALL_LIBDIR})
  set_target_properties(_tangle PROPERTIES INSTALL_RPATH "$ORIGIN/${_tangle_to_lib}")
endif()
install(TARGETS _tangle LIBRARY DESTINATION ${TANGLE_PYTHON_SITE}/tangle)
install(FILES tangle/__init__.py DESTINATION ${TANGLE_PYTHON_SITE}/tangle)

if(TANGLE_BUILD_TESTS)
  add_test(NAME python_tests COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg" TIMEOUT 900)
  # The installed package used from outside the tree: the C++ example and the Python module.
  add_test(NAME install_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/install_check.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install_check PROPERTIES TIMEOUT 900)
endif()
