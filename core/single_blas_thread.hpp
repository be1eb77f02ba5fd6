#pragma once
/// One OpenBLAS thread while an object of this type lives, for phases whose BLAS calls are small or
/// memory-bound (triangular solves with one right-hand side, a multigrid set-up's dense kernels).
/// OpenBLAS's idle threads spin in sched_yield between such calls and take the second core from
/// the work that is threaded: pd_sen_fracture.yaml's re-solves on an old factor took 15.7 s with
/// two BLAS threads and 4.7 s with one; PETSc's GAMG on pd_ibeam_block.yaml spent 5.4 s of system
/// time in sched_yield with two. Does nothing when the program's BLAS is not OpenBLAS.

// OpenBLAS's thread control, when OpenBLAS is the BLAS the program runs with (weak: absent otherwise).
extern "C" {
void openblas_set_num_threads(int) __attribute__((weak));
int openblas_get_num_threads() __attribute__((weak));
}

namespace peribeam {

/// Sets OpenBLAS to one thread on construction and restores the previous count on destruction.
class SingleBlasThread {
 public:
  SingleBlasThread() {
    if (openblas_set_num_threads && openblas_get_num_threads) {
      threads_ = openblas_get_num_threads();
      openblas_set_num_threads(1);
    }
  }
  ~SingleBlasThread() {
    if (threads_ > 0) openblas_set_num_threads(threads_);
  }
  SingleBlasThread(const SingleBlasThread&) = delete;
  SingleBlasThread& operator=(const SingleBlasThread&) = delete;

 private:
  int threads_ = 0;
};

}  // namespace peribeam
