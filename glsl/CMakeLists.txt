# Every glsl/<stage>/*.comp|vert|frag is compiled to SPIR-V at build time (a GLSL error fails the
# build) and embedded into headon_shaders, looked up by "<stage>/<name>" (e.g. "depth/bilateral").
# Each is also embedded unoptimised, for its names only: -O strips OpName, and the frame graph's
# binding errors name the GLSL block (engine/gpu/shader_interface.cpp).
file(GLOB_RECURSE HEADON_GLSL_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.comp ${CMAKE_CURRENT_SOURCE_DIR}/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/*.frag)
file(GLOB HEADON_GLSL_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.h
     ${CMAKE_CURRENT_SOURCE_DIR}/common/*.glsl)

set(embedded_sources "")
set(registry_entries "")
set(registry_named_entries "")
set(registry_decls "")
foreach(src ${HEADON_GLSL_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  get_filename_component(dir ${rel} DIRECTORY)
  get_filename_component(stem ${rel} NAME_WE)
  set(key "${dir}/${stem}")
  string(MAKE_C_IDENTIFIER "${key}" ident)
  set(spv ${CMAKE_CURRENT_BINARY_DIR}/spv/${key}.spv)
  set(cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded/${ident}.cpp)
  set(named_spv ${CMAKE_CURRENT_BINARY_DIR}/spv/${key}.named.spv)
  set(named_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded/${ident}_named.cpp)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/spv/${dir}
    COMMAND ${HEADON_GLSLC} --target-env=vulkan1.3 -O -Werror -I ${CMAKE_CURRENT_SOURCE_DIR}
            -MD -MF ${spv}.d -o ${spv} ${src}
    DEPENDS ${src} ${HEADON_GLSL_HEADERS}
    DEPFILE ${spv}.d
    COMMENT "glslc ${rel}" VERBATIM)
  add_custom_command(
    OUTPUT ${cpp}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${spv} -DOUTPUT=${cpp} -DSYMBOL=spirv_${ident}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
    DEPENDS ${spv} ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
    COMMENT "embed ${key}" VERBATIM)
  add_custom_command(
    OUTPUT ${named_spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/spv/${dir}
    COMMAND ${HEADON_GLSLC} --target-env=vulkan1.3 -O0 -Werror -I ${CMAKE_CURRENT_SOURCE_DIR}
            -MD -MF ${named_spv}.d -o ${named_spv} ${src}
    DEPENDS ${src} ${HEADON_GLSL_HEADERS}
    DEPFILE ${named_spv}.d
    COMMENT "glslc -O0 ${rel}" VERBATIM)
  add_custom_command(
    OUTPUT ${named_cpp}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${named_spv} -DOUTPUT=${named_cpp} -DSYMBOL=spirv_${ident}_named
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
    DEPENDS ${named_spv} ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
    COMMENT "embed ${key} (names)" VERBATIM)
  list(APPEND embedded_sources ${cpp} ${named_cpp})
  string(APPEND registry_decls "extern const uint32_t spirv_${ident}[]; extern const size_t spirv_${ident}_words;\n")
  string(APPEND registry_decls
         "extern const uint32_t spirv_${ident}_named[]; extern const size_t spirv_${ident}_named_words;\n")
  string(APPEND registry_entries "    {\"${key}\", {spirv_${ident}, spirv_${ident}_words}},\n")
  string(APPEND registry_named_entries "    {\"${key}\", {spirv_${ident}_named, spirv_${ident}_named_words}},\n")
endforeach()

configure_file(${CMAKE_CURRENT_SOURCE_DIR}/shader_registry.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp @ONLY)
add_library(headon_shaders STATIC ${embedded_sources} ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp)
target_include_directories(headon_shaders PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
