// Runs that cannot fit in the machine's memory are refused before they start.
#include "esr/core/errors.h"
#include "esr/pipeline/memory_guard.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

using namespace esr;

TEST(MemoryGuard, InputTooLargeForTheMachineIsRefusedBeforeWork)
{
    // 1 kB a face: 20 million faces on an 8 GB machine would swap or be killed (Blender with it)
    EXPECT_NO_THROW(check_memory(1600000, 50000, 8e9));
    try {
        check_memory(20000000, 50000, 8e9);
        ADD_FAILURE() << "not refused";
    } catch (const InvalidInputError& e) {
        EXPECT_NE(std::string(e.what()).find("20000000 faces needs about 20.1 GB, more than this machine's 8.0 GB"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_THROW(check_memory(1000, std::int64_t(1) << 40, 8e9), InvalidInputError);
}

TEST(MemoryGuard, MemoryEstimateIsTheBoundCheckMemoryApplies)
{
    // 1 kB a face and 2 kB a target vertex; a machine of exactly that size is enough
    EXPECT_DOUBLE_EQ(memory_needed(1000, 0), 1000.0 * 1000.0);
    EXPECT_DOUBLE_EQ(memory_needed(1000, 500), 1000.0 * 1000.0 + 500.0 * 2048.0);
    const double needed = memory_needed(1600000, 50000);
    EXPECT_NO_THROW(check_memory(1600000, 50000, needed));
    EXPECT_THROW(check_memory(1600000, 50000, 0.999 * needed), InvalidInputError);
}
