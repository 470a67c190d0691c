// The one unit of maxinfo_torch_pch_executables, which exists to build the executables'
// precompiled <torch/torch.h> (deep/nets/CMakeLists.txt); it defines nothing.
