#pragma once
// PETSc and SLEPc behind one boundary: an error becomes one exception carrying PETSc's own message
// (no traceback), classified by PETSc's error code into bad input, no answer, or internal failure;
// and the objects are owned, so that nothing leaks when such an exception unwinds.
#include <petscsys.h>

#include <utility>

namespace stripes::io {

// Replaces PETSc's traceback printer (call once, after SlepcInitialize): an error is recorded, not
// printed, and petsc_check turns it into an exception. PETSc's own -on_error_* options still work.
void install_petsc_error_handler();

// Throws for a nonzero ierr: io::InputError (an option or argument PETSc refuses: unknown type,
// out of range, incompatible, unsupported; exit 2), io::NoSolution (a PETSc solver that did not
// converge, a zero pivot; exit 3) or io::InternalError (anything else; exit 4). The message is
// PETSc's, e.g. "PETSc/SLEPc: Unable to find requested ST type nonsense (in STSetType)".
void petsc_check(PetscErrorCode ierr, const char* call);

// The exit-status class of a PETSc error code (2, 3 or 4 as above).
int petsc_error_status(PetscErrorCode ierr);

// A PETSc object destroyed with its owner: `Owned<Mat, MatDestroy> A; petsc_check(MatCreate(..., A.out()), ...)`.
template <class T, PetscErrorCode (*Destroy)(T*)>
class Owned {
 public:
  Owned() = default;
  explicit Owned(T obj) : obj_(obj) {}
  ~Owned() { reset(); }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  Owned(Owned&& o) noexcept : obj_(std::exchange(o.obj_, nullptr)) {}
  Owned& operator=(Owned&& o) noexcept {
    if (this != &o) reset(), obj_ = std::exchange(o.obj_, nullptr);
    return *this;
  }
  T* out() { return reset(), &obj_; }  // for the create call
  T get() const { return obj_; }
  operator T() const { return obj_; }
  void reset() {
    if (obj_) (void)Destroy(&obj_);  // a failure to free is not worth a second error
    obj_ = nullptr;
  }

 private:
  T obj_ = nullptr;
};

}  // namespace stripes::io
