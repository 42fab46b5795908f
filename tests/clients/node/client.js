// A client not written in this project's C++: Node.js with the official @grpc/grpc-js and
// @grpc/proto-loader (versions pinned by package-lock.json), loading proto/gaia/v1/avatar.proto
// at run time, drives gaia-server.
//
//   node client.js PROTO_DIR HOST:PORT  →  prints "<id> <frames> <first frame is a JPEG>"
'use strict';
const path = require('path');
const grpc = require('@grpc/grpc-js');
const loader = require('@grpc/proto-loader');

const [protoDir, address] = process.argv.slice(2);
const definition = loader.loadSync(path.join(protoDir, 'gaia/v1/avatar.proto'), {keepCase: true});
const gaia = grpc.loadPackageDefinition(definition).gaia.v1;
const client = new gaia.AvatarService(address, grpc.credentials.createInsecure());
const deadline = () => Date.now() + 60000;

function fail(err) {
  console.error(`${err.code}: ${err.details || err.message}`);
  process.exit(1);
}

client.CreateIdentity({spec: {seed: 3, shape: [0.5]}}, {deadline: deadline()}, (err, identity) => {
  if (err) fail(err);
  const meta = new grpc.Metadata();
  meta.set('x-avatar-id', identity.id);
  const stream = client.Animate(meta, {deadline: deadline()});
  const frames = [];
  stream.on('data', (r) => { if (r.frame) frames.push(r.frame); });
  stream.on('error', fail);
  stream.on('end', () => {
    const jpeg = frames.length > 0 && frames[0].payload[0] === 0xff && frames[0].payload[1] === 0xd8;
    console.log(`${identity.id} ${frames.length} ${jpeg ? 'True' : 'False'}`);
  });
  stream.write({config: {identity_id: identity.id, output: {format: 'JPEG', width: 64}, policy: 'LOSSLESS'}});
  for (let i = 0; i < 4; i++) stream.write({frame: {sequence: i, expr: [0, 0.3 * i], jaw_pose: [0.05 * i, 0, 0]}});
  stream.write({end: {}});
  stream.end();
});
