// SPDX-License-Identifier: MIT
// (filled in below)
typedef int amph_placeholder_test_readme;
