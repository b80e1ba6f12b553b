# libFuzzer targets, run by bench/bench_fuzz.py (`make fuzz`). The frame decoder and the device
# core are portable code without dependencies (they are built for the AVR firmware too), so their
# target compiles those two sources itself and does not wait for the whole library; the parser
# target links the library.
add_executable(peltier_decoder_fuzz peltier_decoder_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/cpp/src/peltier/protocol.cpp ${PROJECT_SOURCE_DIR}/cpp/src/peltier/device_core.cpp)
target_include_directories(peltier_decoder_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/cpp/include)
target_link_libraries(peltier_decoder_fuzz PRIVATE fracpp_warnings)

add_executable(fotf_parse_fuzz fotf_parse_fuzz.cpp)
target_link_libraries(fotf_parse_fuzz PRIVATE fracpp fracpp_warnings)

foreach(name peltier_decoder_fuzz fotf_parse_fuzz)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
