// Bundles web/ into web/dist/, which rotaryd serves at / (--web-dir).
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

export default defineConfig({
  root: fileURLToPath(new URL('.', import.meta.url)),
  base: '/',
  build: {
    outDir: 'dist',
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
});
