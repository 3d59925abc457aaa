# Fuzz targets (tests/fuzz/fuzz_*.cpp, one per parser or frame handler that
# reads bytes from outside; docs/fuzzing.md). Two builds of each:
#   - the ordinary build: fuzz_TARGET_replay runs the target once on every
#     input of tests/fuzz/corpus/TARGET (the seeds and every crash a
#     campaign found), as a CTest: the found inputs are regression tests;
#   - -DHIL_FUZZ=ON with clang (tools/fuzz configures build-fuzz so):
#     fuzz_TARGET is a libFuzzer binary, everything instrumented with
#     ASan + UBSan.
set(HIL_FUZZ_TARGETS
  candump cia402_drive cia402_master sdo_client ati_device ati_master cia401_module cia401_master can_decode
  config)
set(HIL_FUZZ_LIBS_candump hil::can)
set(HIL_FUZZ_LIBS_cia402_drive hil::cia402)
set(HIL_FUZZ_LIBS_cia402_master hil::cia402)
set(HIL_FUZZ_LIBS_sdo_client hil::canopen)
set(HIL_FUZZ_LIBS_ati_device hil::ati)
set(HIL_FUZZ_LIBS_ati_master hil::ati)
set(HIL_FUZZ_LIBS_cia401_module hil::cia401)
set(HIL_FUZZ_LIBS_cia401_master hil::cia401)
set(HIL_FUZZ_LIBS_can_decode can_decode_lib)
set(HIL_FUZZ_LIBS_config hil::plant hil_controller_lib)

if(HIL_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HIL_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++, "
                      "or run tools/fuzz, which does")
endif()

set(hil_fuzz_all)
foreach(t IN LISTS HIL_FUZZ_TARGETS)
  if(HIL_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set(exe fuzz_${t})
  else()
    add_executable(fuzz_${t}_replay fuzz_${t}.cpp replay_main.cpp)
    set(exe fuzz_${t}_replay)
    add_test(NAME fuzz.${t}.corpus_replays_without_a_crash
             COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    set_tests_properties(fuzz.${t}.corpus_replays_without_a_crash PROPERTIES TIMEOUT 300)
  endif()
  target_link_libraries(${exe} PRIVATE ${HIL_FUZZ_LIBS_${t}})
  list(APPEND hil_fuzz_all ${exe})
endforeach()
add_custom_target(fuzz_all DEPENDS ${hil_fuzz_all})
