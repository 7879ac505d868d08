# libFuzzer targets of dspile's readers (doc/testing.md, scripts/fuzz.sh): one executable fuzz_<target> per reader,
# -fsanitize=fuzzer,address,undefined. Built only with clang and -DDSPILE_LIBFUZZER=ON (tests/CMakeLists.txt).
# For coverage inside the libraries (shellfe_lib, dspile_coupling) the whole tree is compiled with
# -fsanitize=fuzzer-no-link,address,undefined (scripts/fuzz.sh passes it in CMAKE_C_FLAGS / CMAKE_CXX_FLAGS).
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "DSPILE_LIBFUZZER: CMAKE_CXX_FLAGS has no -fsanitize=fuzzer-no-link: the libraries are not "
                  "instrumented, libFuzzer sees the coverage of the target files only (use scripts/fuzz.sh)")
endif()
set(DSPILE_LIBFUZZER_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

# dspile_add_libfuzzer(NAME target SOURCES ... [LIBS ...]): executable fuzz_<target>
function(dspile_add_libfuzzer)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${F_NAME} ${F_SOURCES})
  target_compile_definitions(fuzz_${F_NAME} PRIVATE DSPILE_LIBFUZZER DSPILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(fuzz_${F_NAME} PRIVATE ${DSPILE_LIBFUZZER_FLAGS})
  target_link_options(fuzz_${F_NAME} PRIVATE ${DSPILE_LIBFUZZER_FLAGS})
  target_include_directories(fuzz_${F_NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/closure/src)
  target_link_libraries(fuzz_${F_NAME} PRIVATE dspile_common ${F_LIBS})
endfunction()

dspile_add_libfuzzer(NAME shellfe_input SOURCES fuzz_shellfe_input.cpp LIBS shellfe_lib)
dspile_add_libfuzzer(NAME shellfe_quad_mesh SOURCES fuzz_shellfe_quad_mesh.cpp LIBS shellfe_lib)
dspile_add_libfuzzer(NAME closure_setup SOURCES fuzz_closure_setup.cpp ${FUZZ_CLOSURE_SOURCES})
dspile_add_libfuzzer(NAME closure_data SOURCES fuzz_closure_data.cpp ${FUZZ_CLOSURE_SOURCES})
dspile_add_libfuzzer(NAME coupling_mesh SOURCES fuzz_coupling_mesh.cpp LIBS dspile_coupling)
add_custom_target(dspile_libfuzzers DEPENDS fuzz_shellfe_input fuzz_shellfe_quad_mesh fuzz_closure_setup
                  fuzz_closure_data fuzz_coupling_mesh)

# The seeds of coupling_mesh (tests/fuzz/corpus/coupling_mesh/ is committed; this rewrites it).
add_executable(write_coupling_seeds write_coupling_seeds.cpp)
target_include_directories(write_coupling_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(write_coupling_seeds PRIVATE dspile_mock_partner)
