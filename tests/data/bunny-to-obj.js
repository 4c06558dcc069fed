// Writes the Stanford bunny of the npm package `bunny` as Wavefront OBJ with an MTL.
// Usage (from this directory):  npm pack bunny && tar xzf bunny-*.tgz && node bunny-to-obj.js package > bunny.obj
const bunny = require(require("path").resolve(process.argv[2] || "package"));
const out = ["# The Stanford bunny (Stanford 3D Scanning Repository), from the npm package bunny 1.0.1", "# written by tests/data/bunny-to-obj.js", "mtllib bunny.mtl", "o bunny", "usemtl clay"];
for (const p of bunny.positions) out.push(`v ${p[0]} ${p[1]} ${p[2]}`);
for (const c of bunny.cells) out.push(`f ${c[0] + 1} ${c[1] + 1} ${c[2] + 1}`);
process.stdout.write(out.join("\n") + "\n");
