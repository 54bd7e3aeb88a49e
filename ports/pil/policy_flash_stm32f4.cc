#include "flash_stm32f4.h"
#include "policy_flash.h"

namespace safepilco::pil {
namespace {
stm32f4::Stm32f4Flash g_flash;
}  // namespace

FlashDevice& policy_flash() { return g_flash; }

StoreConfig policy_flash_slots() { return stm32f4::policy_store_config(); }

}  // namespace safepilco::pil
