/* TEST ONLY, never shipped in the FMU: Rust's std imports ProcessPrng from
 * bcryptprimitives.dll (Windows 10 and later); Debian 12's Wine 8.0 lacks it. Placed beside the
 * test master as bcryptprimitives.dll, this forwards it to RtlGenRandom (SystemFunction036). */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
  while (length > 0) {
    ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
    if (!SystemFunction036(data, chunk)) return FALSE;
    data += chunk;
    length -= chunk;
  }
  return TRUE;
}
