# Copies the sequence folder SOURCE to OUT and cuts OUT/FILE (an image) to its first BYTES bytes
# with `head -c` (binary-safe, unlike file(READ)/file(WRITE)): a valid header, a truncated image
# stream, so the sequence opens and the frame fails when it is decoded (cmake -P; eyes.cmake).
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${OUT})
file(COPY ${SOURCE}/ DESTINATION ${OUT})
file(REMOVE ${OUT}/${FILE})
execute_process(COMMAND head -c ${BYTES} ${SOURCE}/${FILE} OUTPUT_FILE ${OUT}/${FILE} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "could not write the truncated ${FILE}")
endif()
