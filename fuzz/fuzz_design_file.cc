// Fuzz target: the design store's reader (text of a chapter-5 design file -> StoredCh5Design).
// Any input must load or be refused with a DesignStoreError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "design_store/design_store.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)fdir::design_store::ParseDesignText(text, "fuzz");
  } catch (const fdir::design_store::DesignStoreError&) {
  }
  return 0;
}
