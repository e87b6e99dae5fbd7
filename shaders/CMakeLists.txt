include(EmbedShaders)
file(GLOB shader_includes CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.glsl)
vkservo_embed_shaders(TARGET vkservo_shaders
  SOURCES conv2d.comp conv2d_subgroup.comp conv2d_texel.comp maxpool2d.comp maxpool2d_texel.comp lrn.comp lrn_texel.comp lrn_maxpool_texel.comp dense.comp dense_texel.comp dense_chain.comp winograd_input.comp winograd_gemm.comp winograd_output.comp roofline_fma.comp roofline_copy.comp roofline_texel.comp
  # fp16 storage, expanded by the build: w16 = fp16 weights (--precision fp16-weights), h16 = fp16
  # activations too (--precision fp16). Texel-weight kernels read fp16 weights through an RGBA16F view
  # of the same build, so they have no w16 form.
  PRECISIONS conv2d.comp:w16,h16 conv2d_subgroup.comp:w16,h16 dense.comp:w16,h16
             conv2d_texel.comp:h16 dense_texel.comp:h16 dense_chain.comp:h16 maxpool2d.comp:h16 maxpool2d_texel.comp:h16
             lrn.comp:h16 lrn_texel.comp:h16 lrn_maxpool_texel.comp:h16 winograd_output.comp:h16
  DEPENDS ${shader_includes})
add_library(vkservo::shaders ALIAS vkservo_shaders)
set_target_properties(vkservo_shaders PROPERTIES EXPORT_NAME shaders)
install(TARGETS vkservo_shaders EXPORT vkservoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/vkservo/shaders/shader_id.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkservo/shaders)
