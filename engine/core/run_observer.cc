#include "engine/core/run_observer.h"

namespace sorter::engine {

RunObserver& NullObserver() {
  static RunObserver observer;
  return observer;
}

}  // namespace sorter::engine
