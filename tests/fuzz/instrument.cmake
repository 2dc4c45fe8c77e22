# Included by the top-level CMakeLists.txt when ZRAK_FUZZ is ON, before any target exists:
# everything is compiled with libFuzzer's coverage and ASan + UBSan (UB is fatal), so a
# finding anywhere in zrak's libraries stops the fuzzer with its stack. Only the targets in
# tests/fuzz link libFuzzer's main (-fsanitize=fuzzer, tests/fuzz/CMakeLists.txt).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ZRAK_FUZZ needs clang (libFuzzer): configure with CXX=clang++-15 "
                      "(make fuzz does), not ${CMAKE_CXX_COMPILER_ID}")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)
