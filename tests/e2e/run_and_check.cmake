# Runs a command and checks its outcome (cmake -P, so e2e tests need nothing but CMake):
#   -DCOMMAND="a;b;c"        the command line
#   -DEXPECT_EXIT=N          it must exit with status N (the CLI's: 1 input or device it cannot use,
#                            2 a bad option or argument); a crash by signal never matches
#   -DEXPECT_OUTPUT=REGEX    and print something matching REGEX
#   -DJSON=FILE -DCHECKS="key<=value;key>=value;key==value;array[]==count"   numbers in the JSON it
#                            wrote (`array[]` is the length of the array `array`)
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT DEFINED EXPECT_EXIT)
  set(EXPECT_EXIT 0)
endif()
# RESULT_VARIABLE holds a number for an exit and a description ("Segmentation fault") for a signal.
if(NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "the command did not exit but was killed: ${rc} (expected exit status ${EXPECT_EXIT})")
elseif(NOT rc EQUAL EXPECT_EXIT)
  message(FATAL_ERROR "exit status ${rc}, expected ${EXPECT_EXIT}")
endif()
if(DEFINED EXPECT_OUTPUT AND NOT "${out}${err}" MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "output does not match '${EXPECT_OUTPUT}'")
endif()
if(DEFINED JSON)
  file(READ ${JSON} text)
  foreach(check ${CHECKS})
    if(check MATCHES "^([a-z0-9_]+)(\\[\\])?(<=|>=|==)(.+)$")
      set(key ${CMAKE_MATCH_1})
      set(op ${CMAKE_MATCH_3})
      set(limit ${CMAKE_MATCH_4})
      if(CMAKE_MATCH_2)
        string(JSON value LENGTH "${text}" ${key})
        set(key "${key}[]")
      else()
        string(JSON value GET "${text}" ${key})
      endif()
      # CMake compares integers only: let Python compare the floats.
      execute_process(COMMAND python3 -c "import sys, operator; v=float('${value}'); l=float('${limit}'); sys.exit(0 if {'<=': operator.le, '>=': operator.ge, '==': operator.eq}['${op}'](v, l) else 1)"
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
