// SPDX-License-Identifier: MIT
// The instruction sets of the LSTM kernels (docs/performance.md, "Inference").
#pragma once

#include <cstdint>

namespace ltsg::learn {

/// The instruction sets the LSTM kernels are compiled for (x86-64; elsewhere only kPortable).
enum class InstructionSet : std::uint8_t { kPortable, kAvx2, kAvx512 };
const char* ToString(InstructionSet isa);  ///< "portable", "avx2", "avx512"
/// Returns true when this CPU and build run `isa`'s kernels.
bool Supports(InstructionSet isa);
/// The widest supported set, or LTSG_ISA=portable|avx2|avx512 when set (and supported): pin it to
/// have bit-identical inference across CPU families (fused multiply-adds differ between sets).
InstructionSet BestInstructionSet();

}  // namespace ltsg::learn
