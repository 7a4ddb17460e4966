<!-- expect: has no XML element -->
