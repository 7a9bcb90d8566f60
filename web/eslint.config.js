// npm run lint: ESLint's recommended rules on every script of web/, and for the
// page's own code (src/) no function over 80 lines, comments and blank lines
// counted: a longer one is split into parts that can be named.
import js from '@eslint/js';
import globals from 'globals';

export default [
  { ignores: ['dist/', 'dist-timings/', 'node_modules/', 'test/browser/screenshots/'] },
  js.configs.recommended,
  {
    rules: {
      // `const { id, ...rest } = o` leaves id out of rest on purpose.
      'no-unused-vars': ['error', { ignoreRestSiblings: true }],
    },
  },
  {
    files: ['src/**/*.js'],
    languageOptions: { globals: globals.browser },
    rules: {
      'max-lines-per-function': ['error', { max: 80 }],
    },
  },
  {
    files: ['test/unit/**/*.js', 'scripts/**/*.mjs', '*.config.js'],
    languageOptions: { globals: globals.node },
  },
  // The browser tests are node scripts whose page.evaluate callbacks run in the page.
  {
    files: ['test/browser/**/*.mjs'],
    languageOptions: { globals: { ...globals.node, ...globals.browser } },
  },
];
