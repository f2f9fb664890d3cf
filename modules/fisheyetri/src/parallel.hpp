// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// cv::parallel_for_ with its ordering told to ThreadSanitizer.
#pragma once

#include <opencv2/core/utility.hpp>

#if defined(__SANITIZE_THREAD__)
#define FISHEYETRI_TSAN_ANNOTATE 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define FISHEYETRI_TSAN_ANNOTATE 1
#endif
#endif
#ifdef FISHEYETRI_TSAN_ANNOTATE
#include <sanitizer/tsan_interface.h>
#endif

namespace cv {
namespace fisheyetri {

/** The thread count of setNumThreads (triangulation.hpp), declared here too so that the batch
 * loop, which does not include the entry-point header, calls it and not cv::getNumThreads()
 * (OpenCV's own count: one per CPU, whatever setNumThreads said). */
CV_EXPORTS int getNumThreads();

namespace detail {

// cv::parallel_for_(range, body, nstripes) for a callable body(const Range&).
//
// cv::parallel_for_ hands the stripes to its backend's pooled workers (TBB in Debian's OpenCV)
// and joins them through synchronization inside uninstrumented libraries, which
// ThreadSanitizer cannot see: it reported the body's destruction after the join as a race with
// a worker's last read of it (TriangulatePoints.OneAndTwoThreadsGiveIdenticalResults). Under
// TSan the two orderings the backend guarantees are annotated, on two separate addresses so that
// the workers are not ordered with each other: everything before the call happens before each
// stripe, and each stripe happens before the return. Without TSan this is cv::parallel_for_.
template <class Body>
void parallelFor(const Range& range, const Body& body, double nstripes) {
    class Stripes : public ParallelLoopBody {
    public:
        explicit Stripes(const Body& b) : body_(b) {}
        void operator()(const Range& r) const override {
#ifdef FISHEYETRI_TSAN_ANNOTATE
            __tsan_acquire(const_cast<char*>(&started));
#endif
            body_(r);
#ifdef FISHEYETRI_TSAN_ANNOTATE
            __tsan_release(const_cast<char*>(&finished));
#endif
        }
        char started = 0, finished = 0;  // the annotations' addresses (never read or written)

    private:
        const Body& body_;
    };
    Stripes stripes(body);
#ifdef FISHEYETRI_TSAN_ANNOTATE
    __tsan_release(&stripes.started);
#endif
    parallel_for_(range, stripes, nstripes);
#ifdef FISHEYETRI_TSAN_ANNOTATE
    __tsan_acquire(&stripes.finished);
#endif
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
