// ESLint (flat config) for the viewer's page code and its browser test: `npm ci && npm run lint`.
'use strict';

const js = require('@eslint/js');
const globals = require('globals');

module.exports = [
  { ignores: ['node_modules/'] },
  js.configs.recommended,
  {
    rules: {
      'no-unused-vars': ['error', { args: 'after-used' }],
      eqeqeq: 'error',
      'no-var': 'error',
      'prefer-const': 'error',
      curly: ['error', 'multi-line'],
      'max-len': ['error', { code: 120 }],
    },
  },
  {
    // The page's modules: classic scripts inlined into the HTML one after another, run in the
    // browser; each names what it offers (/* exported */) and what it uses of the others (/* global */).
    files: ['*.js'],
    ignores: ['eslint.config.js'],
    languageOptions: { sourceType: 'script', ecmaVersion: 2022, globals: globals.browser },
    rules: { strict: ['error', 'global'] },
  },
  {
    files: ['eslint.config.js'],
    languageOptions: { sourceType: 'commonjs', globals: globals.node },
  },
  {
    files: ['test/**/*.mjs'],
    languageOptions: { sourceType: 'module', ecmaVersion: 2022, globals: { ...globals.node, ...globals.browser } },
  },
];
