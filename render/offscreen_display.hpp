#pragma once
/// An X display for VTK's offscreen rendering. Debian's VTK 9.1 is built for X11 only (no OSMesa or
/// EGL window), so without a display the renderer needs a private Xvfb (Mesa software rendering).

namespace peribeam {

/// Makes X rendering possible: when DISPLAY is unset, starts one private Xvfb for this process
/// (a free display number chosen by Xvfb itself, -nolisten tcp), waits until it accepts
/// connections and sets DISPLAY. Xvfb is stopped at exit, and dies with the process if it is
/// killed. Throws InputError naming what is missing when Xvfb cannot be started.
void ensure_display();

/// True when ensure_display started a private Xvfb (for tests and messages).
bool private_display_running();

}  // namespace peribeam
