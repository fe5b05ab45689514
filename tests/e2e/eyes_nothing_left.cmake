# Fails when a refused `headon eyes` run left an output folder or a hidden partial folder in DIR
# (cmake -P; tests/e2e/eyes.cmake).
cmake_minimum_required(VERSION 3.25)
file(GLOB left LIST_DIRECTORIES true ${DIR}/never_* ${DIR}/.never_*)
if(left)
  message(FATAL_ERROR "refused runs left output behind: ${left}")
endif()
