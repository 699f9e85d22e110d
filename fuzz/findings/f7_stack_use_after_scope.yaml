name: any map at all
