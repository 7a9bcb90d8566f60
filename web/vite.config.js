// Bundles web/ into web/dist/, which rotaryd serves at / (--web-dir). The browser
// tests' and benchmark's build, `vite build --mode timings` (npm run
// build:timings), goes to web/dist-timings/ instead and keeps the redraw timings
// hook (window.__rotary, src/redraw_timings.js) that production leaves out.
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

// Fails a production build whose bundle still has the test hook: a use of it
// outside main.js's MODE branch would keep it in.
const noTestHook = {
  name: 'rotary-no-test-hook',
  generateBundle(_options, bundle) {
    for (const file of Object.values(bundle)) {
      if (file.type === 'chunk' && file.code.includes('__rotary')) {
        this.error(`${file.fileName} has window.__rotary, the test build's hook: production must not ship it`);
      }
    }
  },
};

export default defineConfig(({ mode }) => ({
  root: fileURLToPath(new URL('.', import.meta.url)),
  base: '/',
  plugins: mode === 'timings' ? [] : [noTestHook],
  build: {
    outDir: mode === 'timings' ? 'dist-timings' : 'dist',
    emptyOutDir: true,
    assetsDir: 'assets',
    // Hashed names under assets/: the page can be cached for ever, index.html never.
    rollupOptions: {
      output: {
        entryFileNames: 'assets/[name]-[hash].js',
        chunkFileNames: 'assets/[name]-[hash].js',
        assetFileNames: 'assets/[name]-[hash][extname]',
      },
    },
    // No maps: rotaryd ships dist as it is, and the page weight is budgeted.
    sourcemap: false,
    target: 'es2020',
  },
}));
