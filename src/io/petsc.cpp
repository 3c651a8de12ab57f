#include "stripes/io/petsc.hpp"

#include <string>

#include "stripes/io/error.hpp"

namespace stripes::io {
namespace {

// The first message of the error being raised: PETSc calls the handler once where the error starts
// (PETSC_ERROR_INITIAL) and again in every caller that passes it up (PETSC_ERROR_REPEAT).
struct Recorded {
  PetscErrorCode code = 0;
  std::string message, function;
} g_last;

PetscErrorCode record(MPI_Comm, int, const char* fun, const char*, PetscErrorCode n, PetscErrorType p,
                      const char* mess, void*) {
  if (p == PETSC_ERROR_INITIAL) {
    g_last.code = n;
    g_last.function = fun ? fun : "";
    g_last.message = mess ? mess : "";
    if (g_last.message.empty()) {
      const char* text = nullptr;
      PetscErrorMessage(n, &text, nullptr);
      if (text) g_last.message = text;
    }
    // one line: PETSc messages may hold newlines
    for (char& c : g_last.message)
      if (c == '\n') c = ' ';
    while (!g_last.message.empty() && g_last.message.back() == ' ') g_last.message.pop_back();
  }
  return n;
}

}  // namespace

void install_petsc_error_handler() { PetscPushErrorHandler(record, nullptr); }

int petsc_error_status(PetscErrorCode ierr) {
  switch (ierr) {
    case PETSC_ERR_ARG_WRONG:
    case PETSC_ERR_ARG_OUTOFRANGE:
    case PETSC_ERR_ARG_INCOMP:
    case PETSC_ERR_ARG_UNKNOWN_TYPE:
    case PETSC_ERR_USER_INPUT:
    case PETSC_ERR_SUP:
    case PETSC_ERR_OPT_OVERWRITE:
    case PETSC_ERR_FILE_OPEN:
    case PETSC_ERR_FILE_READ:
    case PETSC_ERR_FILE_UNEXPECTED:
      return kExitInput;
    case PETSC_ERR_NOT_CONVERGED:
    case PETSC_ERR_CONV_FAILED:
    case PETSC_ERR_MAT_LU_ZRPVT:
    case PETSC_ERR_MAT_CH_ZRPVT:
      return kExitNoSolution;
    default:
      return kExitInternal;
  }
}

void petsc_check(PetscErrorCode ierr, const char* call) {
  if (!ierr) return;
  std::string what = g_last.code == ierr && !g_last.message.empty() ? g_last.message : std::string();
  if (what.empty()) {
    const char* text = nullptr;
    PetscErrorMessage(ierr, &text, nullptr);
    what = text ? text : "error " + std::to_string(ierr);
  }
  const std::string where = g_last.code == ierr && !g_last.function.empty() ? g_last.function : std::string(call);
  const std::string line = "PETSc/SLEPc: " + what + " (in " + where + ")";
  g_last = {};
  switch (petsc_error_status(ierr)) {
    case kExitInput:
      throw InputError(line);
    case kExitNoSolution:
      throw NoSolution(line);
    default:
      throw InternalError(line);
  }
}

}  // namespace stripes::io
