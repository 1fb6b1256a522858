// Error reporting behind the C ABI: one "last error" string per module
// instance, and a guard that turns MuJoCo's fatal errors into return codes.
#ifndef MOCON_ERROR_H_
#define MOCON_ERROR_H_

#include <exception>
#include <string>
#include <utility>

namespace mocon {

// Thrown by the mju_user_error handler that guarded() installs: MuJoCo's
// default handler would print and exit(), taking the wasm module with it.
struct MujocoError : std::exception {
  std::string msg;
  explicit MujocoError(std::string m) : msg(std::move(m)) {}
  const char* what() const noexcept override { return msg.c_str(); }
};

void set_error(const std::string& msg);
void clear_error();
void install_mujoco_handlers();

template <typename T>
T fail(T value, const std::string& msg) {
  set_error(msg);
  return value;
}

// Runs body(); a MuJoCo error or any C++ exception inside becomes
// fail(on_error, message) instead of an abort.
template <typename T, typename F>
T guarded(T on_error, F&& body) {
  install_mujoco_handlers();
  try {
    return body();
  } catch (const std::exception& e) {
    return fail(on_error, std::string("MuJoCo: ") + e.what());
  } catch (...) {
    return fail(on_error, "unknown error");
  }
}

}  // namespace mocon

#endif  // MOCON_ERROR_H_
