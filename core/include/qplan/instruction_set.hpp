#pragma once
// The widest x86 vector instruction set the including translation unit is
// compiled for, by the compiler's predefined macros: what code compiled here
// may run (GCC vector extensions, autovectorised loops). A build for
// -march=native says what that machine has; the portable build says "sse2"
// (x86-64's baseline). Recorded in run.json and bench summaries for qplan
// itself and for a policy's kernels (PolicySpecs::kernel_instruction_set;
// docs/reliability.md, "What a run records").
namespace qplan {

#if defined(__AVX512F__)
inline constexpr const char* kCompiledInstructionSet = "avx512f";
#elif defined(__AVX2__)
inline constexpr const char* kCompiledInstructionSet = "avx2";
#elif defined(__AVX__)
inline constexpr const char* kCompiledInstructionSet = "avx";
#elif defined(__SSE2__)
inline constexpr const char* kCompiledInstructionSet = "sse2";
#else
inline constexpr const char* kCompiledInstructionSet = "scalar";
#endif

}  // namespace qplan
