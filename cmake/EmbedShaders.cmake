# vkservo_embed_shaders(TARGET name SOURCES a.comp b.comp ... [PRECISIONS source.comp:w16,h16 ...]
#                       [VARIANTS name:source.comp:DEFINE[,DEFINE] ...])
#
# Compiles each GLSL compute shader to SPIR-V at build time (a compile error fails the
# build) and writes a registry that maps ShaderId to the embedded words. PRECISIONS
# expands a source along the precision axis: w16 builds <name>_w16 with WEIGHTS_FP16 (fp16
# weights from storage buffers), h16 builds <name>_h16 with ACTIVATIONS_FP16 and, where the
# source has a w16 form, WEIGHTS_FP16 too (network/kernel_variants.hpp picks among them).
# A variant is one source compiled again with other defines (name:source.comp:DEFINE,DEFINE).
# generated/shader_manifest.txt lists each build (name, source, defines) for the test that
# checks the runtime's reading of the SPIR-V against glslang's own reflection.
function(vkservo_embed_shaders)
  cmake_parse_arguments(ARG "" "TARGET" "SOURCES;PRECISIONS;VARIANTS;DEPENDS" ${ARGN})
  set(builds)
  foreach(src ${ARG_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    list(APPEND builds "${name}:${src}:")
  endforeach()
  foreach(entry ${ARG_PRECISIONS})
    string(REPLACE ":" ";" parts "${entry}")
    list(GET parts 0 src)
    list(GET parts 1 axes)
    get_filename_component(name ${src} NAME_WE)
    string(REPLACE "," ";" axes "${axes}")
    set(weights "")
    if("w16" IN_LIST axes)
      list(APPEND builds "${name}_w16:${src}:WEIGHTS_FP16")
      set(weights "WEIGHTS_FP16,")
    endif()
    if("h16" IN_LIST axes)
      list(APPEND builds "${name}_h16:${src}:${weights}ACTIVATIONS_FP16")
    endif()
  endforeach()
  list(APPEND builds ${ARG_VARIANTS})
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
  file(MAKE_DIRECTORY ${gen_dir}/vkservo/shaders)
  set(headers)
  set(enum_entries "")
  set(table_entries "")
  set(includes "")
  set(manifest "")
  foreach(build ${builds})
    string(REPLACE ":" ";" parts "${build}")
    list(GET parts 0 name)
    list(GET parts 1 src)
    list(LENGTH parts part_count)
    set(defines)
    if(part_count GREATER 2)
      list(GET parts 2 define_list)
      string(REPLACE "," ";" define_list "${define_list}")
      foreach(define ${define_list})
        list(APPEND defines -D${define})
      endforeach()
    endif()
    set(header ${gen_dir}/vkservo/shaders/${name}.spv.h)
    add_custom_command(
      OUTPUT ${header}
      COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 -Os
              -I${CMAKE_CURRENT_SOURCE_DIR} ${defines}
              --vn vkservo_spirv_${name} -o ${header} ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src} ${ARG_DEPENDS}
      COMMENT "Compiling shader ${name} (${src}) to SPIR-V"
      VERBATIM)
    list(APPEND headers ${header})
    string(REPLACE ";" " " define_text "${defines}")
    string(APPEND manifest "${name} ${CMAKE_CURRENT_SOURCE_DIR}/${src} ${define_text}\n")
    string(APPEND includes "#include \"vkservo/shaders/${name}.spv.h\"\n")
    string(APPEND enum_entries "  ${name},\n")
    string(APPEND table_entries "    {\"${name}\", {vkservo_spirv_${name}, std::size(vkservo_spirv_${name})}},\n")
  endforeach()
  file(WRITE ${gen_dir}/shader_manifest.txt "${manifest}")
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/shader_id.hpp.in ${gen_dir}/vkservo/shaders/shader_id.hpp @ONLY)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/shader_registry.cpp.in ${gen_dir}/shader_registry.cpp @ONLY)
  add_library(${ARG_TARGET} STATIC ${gen_dir}/shader_registry.cpp ${headers})
  target_include_directories(${ARG_TARGET} PUBLIC
    $<BUILD_INTERFACE:${gen_dir}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()
