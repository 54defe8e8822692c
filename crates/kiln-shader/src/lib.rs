//! WGSL shaders checked against graphs.
