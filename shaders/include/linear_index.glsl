// One invocation per element over a 2-D grid of workgroups, so element counts above
// maxComputeWorkGroupCount[0] * local size still fit (runtime::linear_grid builds the grid).
uint linear_invocation_index() {
  return gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
}
