// Linked into the plain Box2D peer loop by bench/peers.py (the peer's own source is not touched):
// Box2D's profile timers made no-ops, as src/physics/world.cc makes them in dmiasim, so that the
// loop can be compared with plain Box2D both as Box2D ships (timers on) and like for like.
#include <box2d/b2_timer.h>

b2Timer::b2Timer() { Reset(); }
void b2Timer::Reset() {
#if defined(__linux__) || defined(__APPLE__)
  m_start_sec = 0;
  m_start_usec = 0;
#endif
}
float b2Timer::GetMilliseconds() const { return 0.0f; }
