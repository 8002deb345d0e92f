#pragma once
// Counts calls of the global operator new in this test binary (replaced in allocation_counter.cpp),
// so tests can prove that real-time code paths never allocate.
#include <cstddef>

namespace hil::plant::test {

std::size_t allocation_count() noexcept;

}  // namespace hil::plant::test
