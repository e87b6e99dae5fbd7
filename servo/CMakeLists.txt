# servo/ (pose maths, servo loop, simulator) arrives with issue 4; it will include no
# Vulkan header (see DESIGN.md).
