// The element type of a kernel's weight binding: fp32, or fp16 storage where the build
// compiled the shader with WEIGHTS_FP16 (its "_w16" variant, for --precision fp16-weights:
// half the bytes read). Every weight is read as float(w[i]): arithmetic stays fp32.
#ifdef WEIGHTS_FP16
#extension GL_EXT_shader_16bit_storage : require
#define weight_t float16_t
#else
#define weight_t float
#endif
