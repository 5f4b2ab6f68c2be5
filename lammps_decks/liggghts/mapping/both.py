import sys,subprocess,os,shutil
sys.path.insert(0,'/tmp/lg/bin')
def frames(p):
    out=[];L=open(p).read().split('\n');k=0
    while k<len(L):
        if L[k].startswith('ITEM: TIMESTEP'):
            n=int(L[k+3]); cols=L[k+8].split()[2:]; rows={}
            for l in L[k+9:k+9+n]:
                w=l.split(); rows[int(w[0])]=[float(x) for x in w]
            out.append((int(L[k+1]),cols,rows)); k+=9+n
        else: k+=1
    return out
tag=sys.argv[1]; lv=sys.argv[2].split(); gv=sys.argv[3].split()
for d in ('A','B'): shutil.rmtree(d,ignore_errors=True); os.makedirs(d)
def va(v): 
    r=[]
    for i in range(0,len(v),2): r+=['-var',v[i],v[i+1].replace('~',' ')]
    return r
subprocess.run(['lmp','-in','../'+os.environ.get('LMPDECK','in.lmp')]+va(lv)+['-screen','none'],cwd='A',check=True)
subprocess.run(['liggghts','-in','../'+os.environ.get('LIGDECK','in.lig')]+va(gv)+['-screen','none'],cwd='B',check=True)
a=frames('A/dump.c'); b=frames('B/dump.c')
worst={}
for (s,ca,ra),(s2,cb,rb) in zip(a,b):
    for i in ra:
        for c,(x,y) in enumerate(zip(ra[i],rb[i])):
            col=ca[c]
            scale=max(abs(x),abs(y))
            d=abs(x-y)/scale if scale>0 else 0
            if d>worst.get(col,(0,))[0]: worst[col]=(d,s,i,x,y)
print(tag, ' '.join('%s:%.1e'%(k,v[0]) for k,v in worst.items() if k not in('id','type')))
