#pragma once
// Whether this test binary is built with AddressSanitizer (CI's clang ASan + UBSan build):
// the few tests whose brute-force references take minutes there check fewer points instead.
namespace a3syn::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace a3syn::test
