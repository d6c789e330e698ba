/* A stand-in for Windows' bcryptprimitives.dll, which Debian's wine 8.0 does not have.
 * Rust's std imports ProcessPrng from it (the random keys of HashMap, among others);
 * this forwards to RtlGenRandom (SystemFunction036 in advapi32), which wine has.
 * Test use only: tests/win64/run.sh puts it beside the host .exe, never in the .fmu. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
