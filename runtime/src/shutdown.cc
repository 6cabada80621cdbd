#include "fdir/runtime/shutdown.h"

#include <atomic>
#include <csignal>
#include <thread>

#include <semaphore.h>

namespace fdir::runtime {
namespace {

std::atomic<bool> g_shutdown{false};
sem_t g_signal_semaphore;  // sem_post is async-signal-safe; a watcher thread does the waking

void OnSignal(int) {
  g_shutdown.store(true);
  sem_post(&g_signal_semaphore);
}

}  // namespace

void InstallShutdownHandlers(transport::Participant* participant) {
  sem_init(&g_signal_semaphore, 0, 0);
  std::thread([participant] {
    while (sem_wait(&g_signal_semaphore) != 0) {
    }
    if (participant) participant->Wake();
  }).detach();
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool ShutdownRequested() { return g_shutdown.load(); }

}  // namespace fdir::runtime
