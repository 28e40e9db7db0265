/// <reference types="vitest/config" />
import { defineConfig } from 'vite';
import react from '@vitejs/plugin-react';

// The app lives in web/ (index.html, src/); static assets (demo rigs) in public/ at the root.
export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  plugins: [react()],
  build: {
    outDir: process.env.GLISSOIR_DIST_DIR ?? '../dist',
    emptyOutDir: true,
    target: 'es2022',
  },
  worker: { format: 'es' },
  server: { host: '127.0.0.1', port: 5173, strictPort: false },
  preview: { host: '127.0.0.1', port: 4173, strictPort: true },
  test: {
    root: '.',
    include: ['web/src/**/*.test.ts'],
    environment: 'node',
    testTimeout: 60_000,
  },
});
