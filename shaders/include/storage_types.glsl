// Element types of a kernel's weight and activation bindings: fp32, or fp16 storage where
// the build compiled the shader with WEIGHTS_FP16 (its "_w16" variant, --precision
// fp16-weights) or with both WEIGHTS_FP16 and ACTIVATIONS_FP16 (its "_h16" variant,
// --precision fp16). Every element is read as float(...) and written as its type's
// constructor of a float: arithmetic stays fp32.
#if defined(WEIGHTS_FP16) || defined(ACTIVATIONS_FP16)
#extension GL_EXT_shader_16bit_storage : require
#endif
#ifdef WEIGHTS_FP16
#define weight_t float16_t
#else
#define weight_t float
#endif
#ifdef ACTIVATIONS_FP16
#define act_t float16_t
#else
#define act_t float
#endif
