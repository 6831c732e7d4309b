# Interoperability with other DDS implementations (label `interop`). Needs no Vantage
# target: the IDL is checked with Cyclone DDS's idlc when it is installed, skipped
# otherwise (the script exits 77).
add_test(NAME Idl.CompilesWithIdlc
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/idlc_check.sh ${PROJECT_SOURCE_DIR}/idl/vantage.idl)
set_tests_properties(Idl.CompilesWithIdlc PROPERTIES LABELS interop SKIP_RETURN_CODE 77 TIMEOUT 60)
