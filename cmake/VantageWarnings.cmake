# vantage_set_warnings(target): the project's warning set, per target (never global, so
# third-party and generated code keep their own flags).
function(vantage_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  # GCC 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string` at -O3
  # (GCC bug 105651); it is not about our code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  # With -fsanitize GCC 12 reports a false -Wmaybe-uninitialized inside libstdc++ (the
  # std::function of std::regex's states, plot/svg_chart.cpp); the release build keeps it.
  if(VANTAGE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(VANTAGE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
