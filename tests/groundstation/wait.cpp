#include "wait.h"

#include <QElapsedTimer>
#include <QTest>

namespace vireo::gstest {

bool wait_until(const std::function<bool()>& condition, int timeout_ms) {
  QElapsedTimer timer;
  timer.start();
  while (!condition()) {
    if (timer.elapsed() > timeout_ms) return condition();
    QTest::qWait(10);
  }
  return true;
}

void pump_for(int ms) {
  QElapsedTimer timer;
  timer.start();
  while (timer.elapsed() < ms) QTest::qWait(10);
}

}  // namespace vireo::gstest
