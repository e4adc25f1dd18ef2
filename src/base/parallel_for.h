#pragma once
// The one parallel loop of the library: indices handed out one at a time to a small pool of
// threads, so that uneven work (designs whose evaluation costs 10x more) balances itself.
#include <functional>

namespace halfcar {

// Calls work(i) for i in [0, count) on `threads` threads, the calling thread among them
// (threads <= 0: all hardware threads). `work` must be thread-safe. After the first exception
// no further indices are handed out; it is rethrown once all threads have stopped.
void ParallelFor(long count, int threads, const std::function<void(long)>& work);

// The machine's hardware threads (at least 1): what a thread count of 0 stands for.
int HardwareThreads();

}  // namespace halfcar
