#!/usr/bin/env python3
# Regenerates hlsl-tests/stage/ from spec/stages.md: one check case per intrinsic x stage cell
# that the table marks unavailable, and all-allowed.hlsl using every intrinsic where it is
# allowed. Run from the repository root: python3 tools/gen-stage-cases.py
import re, os
rows=[]
SIGS={}
for line in open('runtime/dxr-abi/src/intrinsics.rs'):
    m=re.match(r'\s*(\w+): wave\("([^"]*)"', line)
    if m: SIGS[m.group(1)]=m.group(2)
for line in open('spec/stages.md'):
    if not line.startswith('| `'): continue
    cells=[c.strip() for c in line.strip().strip('|').split('|')]
    name=cells[0].strip('`'); ret=cells[1].strip('`'); stages=cells[3:10]
    rows.append((name, ret, stages))
STAGES=['raygeneration','intersection','anyhit','closesthit','miss','callable','compute']
SIG={
 'raygeneration':'void Entry()',
 'intersection':'void Entry()',
 'anyhit':'void Entry(inout P p, in A a)',
 'closesthit':'void Entry(inout P p, in A a)',
 'miss':'void Entry(inout P p)',
 'callable':'void Entry(inout P p)',
 'compute':'[numthreads(1, 1, 1)]\nvoid Entry()',
}
def call_line(name, ret):
    if name=='TraceRay':
        pre='    RayDesc r = (RayDesc)0;\n'
        line='    TraceRay(scene, 0, 0xFF, 0, 1, 0, r, q);'
    elif name=='ReportHit':
        pre='    A ha = (A)0;\n'
        line='    ReportHit(1.0, 0, ha);'
    elif name in ('IgnoreHit','AcceptHitAndEndSearch'):
        pre=''; line='    %s();'%name
    elif name=='CallShader':
        pre=''; line='    CallShader(0, q);'
    elif name=='printf':
        pre=''; line='    printf("%d", 1);'
    elif name=='groupshared':
        pre=''; line='    uint v = gs;'
        return pre, line, line.index('gs')+1, 2
    elif name.endswith('Barrier') or name.endswith('WithGroupSync'):
        pre=''; line='    %s();'%name
    elif name.startswith('Wave') or name.startswith('Quad'):
        # Operands from the signature: bool, a value (uint), a lane index, a uint4 mask.
        sig=SIGS[name]
        params=sig[sig.index('(')+1:sig.rindex(')')]
        args=[]
        for p in [p.strip() for p in params.split(',') if p.strip()]:
            args.append({'bool':'true','T':'1u','uint4':'uint4(1, 0, 0, 0)'}.get(p.split()[0], '0u'))
        r={'T':'uint'}.get(ret, ret)
        pre=''; line='    %s v = %s(%s);'%(r, name, ', '.join(args))
    elif name=='dx::HitObject':
        pre=''; line='    dx::HitObject h{k};'
    elif name=='dx::HitObject::TraceRay':
        pre='    RayDesc r = (RayDesc)0;\n'
        line='    dx::HitObject::TraceRay(scene, 0, 0xFF, 0, 1, 0, r, q);'
    elif name=='dx::HitObject::FromRayQuery':
        pre='    RayQuery<RAY_FLAG_NONE> fq{k};\n'
        line='    dx::HitObject::FromRayQuery(fq{k});'
    elif name=='dx::HitObject::MakeMiss':
        pre='    RayDesc mr{k} = (RayDesc)0;\n'
        line='    dx::HitObject::MakeMiss(0, 0, mr{k});'
    elif name=='dx::HitObject::MakeNop':
        pre=''; line='    dx::HitObject::MakeNop();'
    elif name=='dx::HitObject::Invoke':
        # Invoke needs an object: its declaration is a use of the type, annotated in the cells
        # where the type is unavailable too (the two rows have the same stages).
        pre='    dx::HitObject ih{k};\n{TYPE_NOTE}'
        line='    dx::HitObject::Invoke(ih{k}, q);'
    elif name=='dx::MaybeReorderThread':
        pre=''; line='    dx::MaybeReorderThread(0, 0);'
    elif name=='RayQuery':
        pre='    RayDesc rq{k} = (RayDesc)0;\n    RayQuery<RAY_FLAG_NONE> query{k};\n'
        line='    query{k}.TraceRayInline(scene, 0, 0xFF, rq{k});'
    else:
        pre=''; line='    %s v = %s();'%(ret, name)
    col=line.index(name)+1 if name in line else 1
    return pre, line, col, len(name)
count=0
allowed_by_stage={s:[] for s in STAGES}
for name, ret, stages in rows:
    allowed=[STAGES[i] for i in range(len(STAGES)) if stages[i]=='Y']
    for i,s in enumerate(STAGES):
        if stages[i]=='Y':
            allowed_by_stage[s].append((name,ret)); continue
        pre, line, col, width = call_line(name, ret)
        type_note=''
        if '{TYPE_NOTE}' in pre:
            t='dx::HitObject'
            type_note=('//  '+'^'*len(t)+' error[E0400]: `%s` is not available in %s: Entry → %s\n'%(t, s, t)
                       +'//  = `%s` is available in: %s\n'%(t, ', '.join(allowed)))
        pre=pre.replace('{TYPE_NOTE}', type_note).replace('{k}', '')
        line=line.replace('{k}', '')
        carets=' '*(col-3)+'^'*width
        ann='//'+carets+' error[E0400]: `%s` is not available in %s: Entry → %s'%(name, s, name)
        notes=['//'+' '*(col-3)+'= `%s` is available in: %s'%(name, ', '.join(allowed))]
        if name=='HitKind' and s=='intersection':
            notes.append('//'+' '*(col-3)+'= DXC accepts HitKind() in intersection shaders, but its value there is undefined')
        body=f'''//@ test: check
// Generated from spec/stages.md: `{name}` is not available in {s} shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P {{ float4 c; }};
struct A {{ float2 b; }};

[shader("{s}")]
{SIG[s]} {{
    P q = (P)0;
{pre}{line}
{ann}
{chr(10).join(notes)}
}}
'''
        file=name.replace('dx::','').replace('::','.')
        open(f'hlsl-tests/stage/{file}-in-{s}.hlsl','w').write(body)
        count+=1
# the clean pipeline: every intrinsic where it is allowed
parts=['//@ test: check','// Generated from spec/stages.md: every entry stage uses every intrinsic it is allowed. No','// diagnostics.','RaytracingAccelerationStructure scene;','groupshared uint gs;','struct P { float4 c; };','struct A { float2 b; };','']
for s in STAGES:
    parts.append(f'[shader("{s}")]')
    parts.append(SIG[s].replace('Entry', 'Entry_'+s)+' {')
    parts.append('    P q = (P)0;')
    k=0
    for name, ret in allowed_by_stage[s]:
        pre, line, col, _ = call_line(name, ret)
        pre=pre.replace('{TYPE_NOTE}', '')
        line=line.replace(' v = ', ' v%d = '%k).replace('(1.0, 0, ha)', '(1.0, 0, ha%d)'%k)
        pre=pre.replace(' r = ', ' r%d = '%k).replace(' ha = ', ' ha%d = '%k)
        line=line.replace(', r, ', ', r%d, '%k).replace('{k}', str(k))
        pre=pre.replace('{k}', str(k))
        if pre: parts.append(pre.rstrip('\n'))
        parts.append(line)
        k+=1
    parts.append('}')
    parts.append('')
open('hlsl-tests/stage/all-allowed.hlsl','w').write('\n'.join(parts))
print(count)
