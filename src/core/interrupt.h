#pragma once
// Cooperative interruption by SIGINT and SIGTERM. The handler only records the signal; the
// simulation loop and the sweep poll `interrupt_requested()` between steps and runs, finish what
// they are doing, flush their files and exit with `interrupt_exit_code()` (128 + signal: 130 for
// SIGINT, 143 for SIGTERM), as shells do.
namespace dmiasim {

/// Installs the handlers (idempotent). A second signal of the same kind while the first is being
/// handled restores the default action, so a stuck process can still be killed.
void install_interrupt_handlers();

/// True once SIGINT or SIGTERM arrived (or `request_interrupt` was called).
bool interrupt_requested();

/// The signal that arrived first (SIGINT or SIGTERM), or 0.
int interrupt_signal();

/// 128 + interrupt_signal(), or 0 when no signal arrived.
int interrupt_exit_code();

/// For tests and embedding code: behave as if `signal` had arrived.
void request_interrupt(int signal);

/// For tests: forget an earlier signal.
void clear_interrupt();

}  // namespace dmiasim
