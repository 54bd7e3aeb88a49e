// The flash behind the PIL firmware's policy store (safepilco/policy_store.h; the update service,
// docs/flashing.md "Uploading a policy"). One implementation is linked into each image:
//   policy_flash_ram.cc      NOR flash simulated in RAM that the image does not use (QEMU: no
//                             emulated flash controller); it survives a system reset inside one
//                             QEMU process, not the end of QEMU. Address SAFEPILCO_PIL_RAM_FLASH.
//   policy_flash_stm32f4.cc  the STM32F4's flash controller, sectors 1 and 2 (real hardware;
//                             under QEMU every erase reports a failure).
#ifndef SAFEPILCO_PORTS_PIL_POLICY_FLASH_H_
#define SAFEPILCO_PORTS_PIL_POLICY_FLASH_H_

#include "safepilco/policy_store.h"

namespace safepilco::pil {

FlashDevice& policy_flash();
// The two slots' sectors; the server may use less than a sector per slot (kStoreSlotSize).
StoreConfig policy_flash_slots();

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PORTS_PIL_POLICY_FLASH_H_
