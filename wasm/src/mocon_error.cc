#include "mocon_error.h"

#include <mujoco/mujoco.h>

#include "mocon.h"

namespace mocon {
namespace {

thread_local std::string g_last_error;

void on_mujoco_error(const char* msg) { throw MujocoError(msg ? msg : "error"); }

// Warnings are not fatal; keep the text so a caller that sees a bad return
// code can tell what MuJoCo complained about.
void on_mujoco_warning(const char* msg) { g_last_error = std::string("MuJoCo warning: ") + msg; }

}  // namespace

void set_error(const std::string& msg) { g_last_error = msg; }
void clear_error() { g_last_error.clear(); }

void install_mujoco_handlers() {
  mju_user_error = on_mujoco_error;
  mju_user_warning = on_mujoco_warning;
}

}  // namespace mocon

extern "C" const char* mc_last_error(void) { return mocon::g_last_error.c_str(); }
