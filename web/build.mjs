// Bundles src/main.js with three.js into dist/viewer.js (one classic script, so that the
// offline report can inline it) and copies index.html beside it.
import * as esbuild from 'esbuild';
import { copyFileSync, mkdirSync } from 'node:fs';

mkdirSync('dist', { recursive: true });
await esbuild.build({
  entryPoints: ['src/main.js'],
  bundle: true,
  format: 'iife',
  minify: true,
  target: ['es2020'],
  outfile: 'dist/viewer.js',
  legalComments: 'none',
  logLevel: 'warning',
});
copyFileSync('index.html', 'dist/index.html');
console.log('viewer: built dist/viewer.js and dist/index.html');
