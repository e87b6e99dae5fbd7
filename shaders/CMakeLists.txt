include(EmbedShaders)
file(GLOB shader_includes CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.glsl)
vkservo_embed_shaders(TARGET vkservo_shaders
  SOURCES conv2d.comp conv2d_subgroup.comp conv2d_texel.comp maxpool2d.comp maxpool2d_texel.comp lrn.comp lrn_texel.comp dense.comp dense_texel.comp winograd_input.comp winograd_gemm.comp winograd_output.comp roofline_fma.comp roofline_copy.comp roofline_texel.comp
  # fp16 storage: _w16 weights (--precision fp16-weights), _h16 weights and activations (--precision fp16)
  VARIANTS conv2d_w16:conv2d.comp:WEIGHTS_FP16 conv2d_subgroup_w16:conv2d_subgroup.comp:WEIGHTS_FP16
           dense_w16:dense.comp:WEIGHTS_FP16
           conv2d_h16:conv2d.comp:WEIGHTS_FP16,ACTIVATIONS_FP16
           conv2d_subgroup_h16:conv2d_subgroup.comp:WEIGHTS_FP16,ACTIVATIONS_FP16
           dense_h16:dense.comp:WEIGHTS_FP16,ACTIVATIONS_FP16
           conv2d_texel_h16:conv2d_texel.comp:ACTIVATIONS_FP16 dense_texel_h16:dense_texel.comp:ACTIVATIONS_FP16
           maxpool2d_h16:maxpool2d.comp:ACTIVATIONS_FP16 maxpool2d_texel_h16:maxpool2d_texel.comp:ACTIVATIONS_FP16
           lrn_h16:lrn.comp:ACTIVATIONS_FP16 lrn_texel_h16:lrn_texel.comp:ACTIVATIONS_FP16
           winograd_output_h16:winograd_output.comp:ACTIVATIONS_FP16
  DEPENDS ${shader_includes})
add_library(vkservo::shaders ALIAS vkservo_shaders)
set_target_properties(vkservo_shaders PROPERTIES EXPORT_NAME shaders)
install(TARGETS vkservo_shaders EXPORT vkservoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/vkservo/shaders/shader_id.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkservo/shaders)
