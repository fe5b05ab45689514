# Runs a command and checks its outcome (cmake -P, so e2e tests need nothing but CMake):
#   -DCOMMAND="a;b;c"        the command line
#   -DEXPECT_FAIL=ON         it must exit non-zero ...
#   -DEXPECT_OUTPUT=REGEX    ... (or zero) and print something matching REGEX
#   -DJSON=FILE -DCHECKS="key<=value;key>=value"   numbers in the JSON it wrote
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(EXPECT_FAIL)
  if(rc EQUAL 0)
    message(FATAL_ERROR "expected a non-zero exit, got 0")
  endif()
elseif(NOT rc EQUAL 0)
  message(FATAL_ERROR "command failed with exit code ${rc}")
endif()
if(DEFINED EXPECT_OUTPUT AND NOT "${out}${err}" MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "output does not match '${EXPECT_OUTPUT}'")
endif()
if(DEFINED JSON)
  file(READ ${JSON} text)
  foreach(check ${CHECKS})
    if(check MATCHES "^([a-z0-9_]+)(<=|>=)(.+)$")
      set(key ${CMAKE_MATCH_1})
      set(op ${CMAKE_MATCH_2})
      set(limit ${CMAKE_MATCH_3})
      string(JSON value GET "${text}" ${key})
      # CMake compares integers only: let Python compare the floats.
      execute_process(COMMAND python3 -c "import sys; v=float('${value}'); l=float('${limit}'); sys.exit(0 if (v<=l if '${op}'=='<=' else v>=l) else 1)"
                      RESULT_VARIABLE ok)
      if(NOT ok EQUAL 0)
        message(FATAL_ERROR "${key} = ${value}, required ${op} ${limit}")
      endif()
      message("${key} = ${value} (required ${op} ${limit}): ok")
    else()
      message(FATAL_ERROR "bad check '${check}'")
    endif()
  endforeach()
endif()
