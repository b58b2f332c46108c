/* Test-only stand-in for Windows 10's bcryptprimitives.dll, which Wine 8.0
 * lacks: Rust's std (1.78 and later) takes its random bytes from ProcessPrng
 * there, so without it no Rust program or DLL loads under that wine. This one
 * forwards to BCryptGenRandom, which wine has. tests/win64/setup builds it
 * with mingw-w64 into the test wine prefix's system32; it is never shipped. */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (BCryptGenRandom(NULL, data, chunk, BCRYPT_USE_SYSTEM_PREFERRED_RNG) != 0)
            return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE; /* Windows' ProcessPrng always succeeds */
}
