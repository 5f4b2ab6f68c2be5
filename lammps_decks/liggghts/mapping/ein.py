import math,sys
def powint(x,n):
    y=1.0; w=x
    while n:
        if n&1: y*=w
        n>>=1; w*=w
    return y
def tsuji(e):
    return 1.2728-4.2783*e+11.087*e*e-22.348*e*e*e+27.467*powint(e,4)-18.022*powint(e,5)+4.8218*powint(e,6)
def target(e):
    l=math.log(e); b=l/math.sqrt(l*l+math.pi*math.pi); return math.sqrt(5)*abs(b)
e=float(sys.argv[1]); t=target(e)
lo,hi=0.05,1.0   # tsuji decreasing in e on this range
for _ in range(200):
    mid=0.5*(lo+hi)
    if tsuji(mid)>t: lo=mid
    else: hi=mid
print(repr(lo), tsuji(lo), t, (tsuji(lo)-t)/t)
