// Counts heap allocations of the test binary it is linked into (operator new is replaced
// program-wide in allocation_counter.cpp).
#pragma once

namespace axo::test {
long allocations();
}
